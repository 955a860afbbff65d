<?xml version="1.0" ?>
<!-- corpus: four problems in one file are all reported in one run, first one shown here.
     expect-issues: 4
     expect-line: 8
     expect: tag <iterations_per_split> expects an integer, got '1e3' -->
<number_of_particles> 32 </number_of_particles>

<iterations_per_split> 1e3 </iterations_per_split>
<procrustes_scaling> 2 </procrustes_scaling>
<optimisation_iterations> 100 </optimisation_iterations>
<inputs> no_such_segmentation.nrrd </inputs>
