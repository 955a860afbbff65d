<!-- expect 3 seed -->
<family>torus</family>
<seed>abc</seed>
