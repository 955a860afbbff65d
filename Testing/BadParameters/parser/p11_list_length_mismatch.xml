<?xml version="1.0" ?>
<!-- corpus: two domains per shape but one particle count.
     expect-line: 6
     expect: tag <number_of_particles> has 1 values but <domains_per_shape> is 2 -->
<domains_per_shape> 2 </domains_per_shape>
<number_of_particles> 32 </number_of_particles>
