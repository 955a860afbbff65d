<?xml version="1.0" ?>
<!-- corpus: a parameter tag holds an element instead of text.
     expect-line: 6
     expect: tag <inputs> must hold text, not nested elements -->
<number_of_particles> 32 </number_of_particles>
<inputs>
  <file>present_input.txt</file>
</inputs>
