<?xml version="1.0" ?>
<!-- corpus: an integer tag holds a word (the reference's atoi would read 0).
     expect-line: 5
     expect: tag <optimization_iterations> expects an integer, got 'abc' -->
<optimization_iterations>abc</optimization_iterations>
<number_of_particles> 32 </number_of_particles>
