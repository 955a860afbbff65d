# An attribute on a step (or any element of a groom file) was ignored.
expect="g.xml:6: step <distance>: <distance> has attribute 'isovalue'; groom file elements take no attributes"
setup() { make_segmentations && groom_file "" '<distance isovalue="0.5"/>'; }
run_case() { "$BIN/pssm-groom" g.xml; }
