# An output that is not a regular file (a FIFO; a device node as root) would have been replaced.
expect="output --csv '$W/out.csv' exists and is not a regular file (a FIFO); it would be replaced"
setup() { printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > m.off && mkfifo out.csv; }
run_case() { "$BIN/pssm-geodesics" distance --mesh m.off --source-vertices 0 --csv out.csv; }
