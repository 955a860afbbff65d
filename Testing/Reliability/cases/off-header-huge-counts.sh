# An OFF header declaring 2e9 vertices: std::bad_alloc; now nothing is allocated beyond the file's lines.
expect="h.off:3: unexpected end of file, expected a vertex"
setup() { printf 'OFF\n2000000000 1 0\n0 0 0\n' > h.off; }
run_case() { "$BIN/pssm-geodesics" distance --mesh h.off --source-vertices 0 --csv out.csv; }
