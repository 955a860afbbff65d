# The same input reached through a hard link (another name, the same inode).
expect="output --dump-params 'link.off' would overwrite input tag <mesh>"
setup() { printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > m.off && ln m.off link.off; }
run_case() { "$BIN/pssm-geodesics" distance --mesh m.off --source-vertices 0 --csv out.csv --dump-params link.off; }
