# --validate passed a truncated binary PLY; it now walks the file as the run does.
expect="t.ply:9: PLY header declares 3 vertex, 1 face (at least 37 bytes)"
setup() {
  printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0123456789' > t.ply
}
run_case() { "$BIN/pssm-geodesics" distance --mesh t.ply --source-vertices 0 --csv out.csv --validate; }
