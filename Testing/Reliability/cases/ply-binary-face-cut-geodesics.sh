# Vertices complete, the face list cut in the middle of its indices.
expect="t.ply: truncated PLY file: element 'face' 0 of 1 (declared on line 7) ends past the end of the file"
setup() {
  printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n' > t.ply
  head -c 36 /dev/zero >> t.ply
  printf '\003\000\000\000\000\001\000' >> t.ply
}
run_case() { "$BIN/pssm-geodesics" distance --mesh t.ply --source-vertices 0 --csv out.csv; }
