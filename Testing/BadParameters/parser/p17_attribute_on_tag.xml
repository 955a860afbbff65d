<?xml version="1.0" ?>
<!-- corpus: an attribute on a parameter tag would be silently ignored by the reference.
     expect-line: 6
     expect: tag <relative_weighting> has attribute 'unit'; parameter tags take no attributes -->
<number_of_particles> 32 </number_of_particles>
<relative_weighting unit="none"> 1.0 </relative_weighting>
