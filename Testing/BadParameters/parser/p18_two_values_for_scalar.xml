<?xml version="1.0" ?>
<!-- corpus: a single-valued tag holds a list.
     expect-line: 6
     expect: tag <starting_regularization> expects one number, got '1000 10' -->
<number_of_particles> 32 </number_of_particles>
<starting_regularization> 1000 10 </starting_regularization>
