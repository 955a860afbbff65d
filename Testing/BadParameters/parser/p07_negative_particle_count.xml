<?xml version="1.0" ?>
<!-- corpus: a negative particle count.
     expect-line: 5
     expect: tag <number_of_particles> value -32 is out of range (must be >= 1) -->
<number_of_particles> -32 </number_of_particles>
