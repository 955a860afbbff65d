# --dump-params naming the parameter file itself replaced it.
expect="output --dump-params 'p.xml' would overwrite input parameter file"
setup() { printf '<count>3</count>\n' > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --dump-params p.xml; }
