# groom's --report naming the groom file replaced it.
expect="output report 'g.xml' would overwrite input parameter file 'g.xml'"
setup() { copy_dts 0 1 && groom_file; }
run_case() { "$BIN/pssm-groom" g.xml --report g.xml; }
