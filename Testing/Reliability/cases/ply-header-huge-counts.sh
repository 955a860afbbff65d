# A PLY header declaring 2e9 vertices: std::bad_alloc inside VTK; now checked against the file.
expect="h.ply:7: PLY header declares 2000000000 vertex (at least 24000000000 bytes) but the file holds only 0 bytes after the header"
setup() { printf 'ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n' > h.ply; }
run_case() { "$BIN/pssm-geodesics" distance --mesh h.ply --source-vertices 0 --csv out.csv --validate; }
