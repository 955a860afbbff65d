<?xml version="1.0" ?>
<!-- corpus: the required number_of_particles is absent; reported at the end of the file.
     expect-line: 6
     expect: missing required tag <number_of_particles> -->
<optimization_iterations> 100 </optimization_iterations>
<relative_weighting> 1.0 </relative_weighting>
