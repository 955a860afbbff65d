<?xml version="1.0" ?>
<!-- corpus: a numeric tag left empty.
     expect-line: 6
     expect: tag <ending_regularization> expects a number, got nothing -->
<number_of_particles> 32 </number_of_particles>
<ending_regularization></ending_regularization>
