<?xml version="1.0" ?>
<!-- corpus: a comment is never closed.
     expect-line: 6
     expect: malformed XML: unterminated comment -->
<number_of_particles> 32 </number_of_particles>
<!-- this comment runs to the end of the file
<optimization_iterations> 100 </optimization_iterations>
