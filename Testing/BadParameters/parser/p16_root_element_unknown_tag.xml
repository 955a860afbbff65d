<?xml version="1.0" ?>
<!-- corpus: the root-element layout is accepted; an unknown tag inside it is still named.
     expect-line: 8
     expect: unknown tag <use_normal> (did you mean <use_normals>?) -->
<optimize>
  <number_of_particles> 32 </number_of_particles>
  <use_normals> 1 </use_normals>
  <use_normal> 1 </use_normal>
</optimize>
