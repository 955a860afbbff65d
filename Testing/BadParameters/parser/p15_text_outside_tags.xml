<?xml version="1.0" ?>
<!-- corpus: a value written outside any tag (its tag was lost).
     expect-line: 6
     expect: text outside any tag: '100' -->
<number_of_particles> 32 </number_of_particles>
100
<relative_weighting> 1.0 </relative_weighting>
