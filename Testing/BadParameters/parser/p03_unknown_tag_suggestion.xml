<?xml version="1.0" ?>
<!-- corpus: a misspelled tag is reported with the nearest known tag.
     expect-line: 6
     expect: unknown tag <number_of_particle> (did you mean <number_of_particles>?) -->
<optimization_iterations> 100 </optimization_iterations>
<number_of_particle> 32 </number_of_particle>
