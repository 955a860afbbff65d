# <transform_file> naming the groom file itself, found by --validate.
expect="output transform_file '$W/g.xml' would overwrite input parameter file 'g.xml'"
setup() { make_segmentations && groom_file "<transform_file>g.xml</transform_file>"; }
run_case() { "$BIN/pssm-groom" g.xml --validate; }
