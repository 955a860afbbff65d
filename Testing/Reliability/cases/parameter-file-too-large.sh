# A parameter file above the documented limit (16 MiB) is refused before reading (a sparse file here).
expect="big.xml: parameter file is 17825792 bytes, more than the limit of 16777216 bytes"
setup() { truncate -s 17M big.xml; }
run_case() { "$BIN/pssm-generate" big.xml --validate; }
