<?xml version="1.0" ?>
<!-- corpus: a 0/1 flag holds "yes".
     expect-line: 6
     expect: tag <procrustes_scaling> expects a 0/1 flag, got 'yes' -->
<number_of_particles> 32 </number_of_particles>
<procrustes_scaling>yes</procrustes_scaling>
