<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a 0/1 flag given as "yes".
     expect-line: 7
     expect: tag <write_meshes> expects a 0/1 flag, got 'yes' -->
<family>ellipsoid</family>
<count>3</count>
<write_meshes>yes</write_meshes>
