# A mesh whose faces are all degenerate gave inf distances with exit 0.
expect="d.off: all 2 faces of the mesh are degenerate (zero area or a repeated vertex)"
setup() { printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 1 3\n' > d.off; }
run_case() { "$BIN/pssm-geodesics" distance --mesh d.off --source-vertices 0 --csv out.csv; }
