# groom's --report naming the groom file replaced it.
expect="output report 'g.xml' would overwrite input parameter file 'g.xml'"
setup() { make_segmentations && groom_file; }
run_case() { "$BIN/pssm-groom" g.xml --report g.xml; }
