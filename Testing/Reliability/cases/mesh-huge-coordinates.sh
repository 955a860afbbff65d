# Vertices at +-1e308 were merged by the repair (their squared distances overflow); now refused.
expect="h.off: vertex coordinate 1e+308 is beyond +-1e150 (squared distances between vertices would overflow)"
setup() { printf 'OFF\n3 1 0\n0 0 0\n1e308 0 0\n0 -1e308 0\n3 0 1 2\n' > h.off; }
run_case() { "$BIN/pssm-geodesics" distance --mesh h.off --source-vertices 0 --csv out.csv; }
