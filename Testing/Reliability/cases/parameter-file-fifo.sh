# A parameter file that is a FIFO blocked forever.
expect="p.xml: parameter file is not a regular file (a FIFO)"
setup() { mkfifo p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --validate; }
