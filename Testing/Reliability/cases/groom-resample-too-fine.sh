# resample to 0.001: exit 1 inside ITK; now exit 2 naming the step and the estimate, nothing written.
expect="step <resample>: spacing 0.001 gives a grid of 19001x19001x19001 voxels: needs about"
setup() { make_segmentations && groom_file "" '<binarize><threshold>0</threshold></binarize>
<resample><spacing>0.001</spacing></resample>'; }
run_case() { "$BIN/pssm-groom" g.xml; }
