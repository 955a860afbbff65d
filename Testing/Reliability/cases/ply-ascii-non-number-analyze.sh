# pssm-analyze read its mesh_files late, inside VTK's PLY reader, which aborted; now checked first (and in --validate).
expect="a.ply:11: element 'vertex' property 'z': 'x' is not a finite number"
setup() {
  printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n' > a.ply
  for i in 0 1 2; do printf '0 0 %s\n1 0 0\n0 1 0\n0 0 1\n' "$i" > s$i.particles; done
  printf '<point_files>s0.particles s1.particles s2.particles</point_files>\n<mesh_files>a.ply a.ply a.ply</mesh_files>\n<output_dir>out</output_dir>\n' > analysis.xml
}
run_case() { "$BIN/pssm-analyze" analysis.xml; }
