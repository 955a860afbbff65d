# groom's --report naming an input image replaced it.
expect="output report 'e0.nrrd' would overwrite input image '$W/e0.nrrd'"
setup() { make_segmentations && groom_file; }
run_case() { "$BIN/pssm-groom" g.xml --report e0.nrrd; }
