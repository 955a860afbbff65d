<?xml version="1.0" ?>
<!-- corpus: iterations below zero.
     expect-line: 6
     expect: tag <optimization_iterations> value -1 is out of range (must be >= 0) -->
<number_of_particles> 32 </number_of_particles>
<optimization_iterations> -1 </optimization_iterations>
