<?xml version="1.0" ?>
<!-- corpus: an integer tag holds 1.5 (the reference's atoi would read 1).
     expect-line: 6
     expect: tag <iterations_per_split> expects an integer, got '1.5' -->
<number_of_particles> 32 </number_of_particles>
<iterations_per_split> 1.5 </iterations_per_split>
