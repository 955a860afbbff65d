# pssm-groom /dev/zero read gigabytes.
expect="/dev/zero: groom file is not a regular file (a device)"
setup() { :; }
run_case() { "$BIN/pssm-groom" /dev/zero; }
