# pad 10000: exit 1 with std::bad_alloc; now exit 2 naming the step and the estimate, nothing written.
expect="step <pad>: voxels 10000 gives an image of 20020x20020x20020 voxels: needs about"
setup() { make_segmentations && groom_file "" '<binarize><threshold>0</threshold></binarize>
<pad><voxels>10000</voxels></pad>'; }
run_case() { "$BIN/pssm-groom" g.xml; }
