<?xml version="1.0" ?>
<!-- corpus: the second input file does not exist (the first does, beside this file).
     expect-line: 6
     expect: no_such_segmentation.nrrd' does not exist -->
<number_of_particles> 32 </number_of_particles>
<inputs>
present_input.txt
no_such_segmentation.nrrd
</inputs>
