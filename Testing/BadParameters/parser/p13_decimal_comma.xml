<?xml version="1.0" ?>
<!-- corpus: a decimal comma, as a German locale would write it.
     expect-line: 6
     expect: tag <relative_weighting> expects a number, got '0,5' -->
<number_of_particles> 32 </number_of_particles>
<relative_weighting> 0,5 </relative_weighting>
