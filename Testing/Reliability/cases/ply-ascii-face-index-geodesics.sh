# A face naming a vertex the file does not have.
expect="a.ply:13: element 'face': vertex index 7 out of range (the file has 3 vertices)"
setup() {
  printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' > a.ply
}
run_case() { "$BIN/pssm-geodesics" distance --mesh a.ply --source-vertices 0 --csv out.csv --validate; }
