<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a shape family that does not exist.
     expect-line: 5
     expect: tag <family> 'cube' is not one of -->
<family>cube</family>
<count>3</count>
