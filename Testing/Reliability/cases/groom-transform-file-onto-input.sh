# groom's <transform_file> naming an input image replaced it.
expect="output transform_file '$W/e1.nrrd' would overwrite input image '$W/e1.nrrd'"
setup() { make_segmentations && groom_file "<transform_file>e1.nrrd</transform_file>"; }
run_case() { "$BIN/pssm-groom" g.xml; }
