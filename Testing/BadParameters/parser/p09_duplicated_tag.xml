<?xml version="1.0" ?>
<!-- corpus: the same tag twice; the second is reported with the line of the first.
     expect-line: 7
     expect: duplicated tag <relative_weighting> (first given on line 6) -->
<number_of_particles> 32 </number_of_particles>
<relative_weighting> 1.0 </relative_weighting>
<relative_weighting> 10.0 </relative_weighting>
