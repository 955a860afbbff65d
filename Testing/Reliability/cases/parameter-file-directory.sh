# A parameter file that is a directory.
expect="d.xml: is a directory, not a parameter file"
setup() { mkdir d.xml; }
run_case() { "$BIN/pssm-analyze" d.xml; }
