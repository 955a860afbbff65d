# An ASCII PLY with a non-number aborted pssm-geodesics inside VTK's PLY reader.
expect="a.ply:11: element 'vertex' property 'z': 'x' is not a finite number"
setup() {
  printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n' > a.ply
}
run_case() { "$BIN/pssm-geodesics" distance --mesh a.ply --source-vertices 0 --csv out.csv; }
