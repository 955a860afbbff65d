<?xml version="1.0" ?>
<!-- corpus: the closing tag of optimization_iterations is misspelled.
     expect-line: 5
     expect: malformed XML: closing tag does not match the open tag -->
<optimization_iterations> 100 </optimization_iteration>
<number_of_particles> 32 </number_of_particles>
