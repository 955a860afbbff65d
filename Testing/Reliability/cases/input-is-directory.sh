# An input that is a directory was reported as "does not exist".
expect="analysis.xml:1: tag <point_files>: input file '$W/d' is not a regular file (a directory)"
setup() { mkdir d && printf '<point_files>d</point_files>\n' > analysis.xml; }
run_case() { "$BIN/pssm-analyze" analysis.xml --validate; }
