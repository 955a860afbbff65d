# A parameter file that is /dev/urandom read gigabytes.
expect="/dev/urandom: parameter file is not a regular file (a device)"
setup() { :; }
run_case() { "$BIN/pssm-optimize" /dev/urandom --validate; }
