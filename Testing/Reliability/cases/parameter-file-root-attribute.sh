# An attribute on the root element of a parameter file was ignored.
expect="p.xml:1: root element <generate> has attribute 'version'; parameter files take no attributes"
setup() { printf '<generate version="2">\n<count>3</count>\n</generate>\n' > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --validate --output-dir out; }
