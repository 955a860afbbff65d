# pssm-analyze --validate passed a truncated binary template mesh.
expect="t.ply:9: PLY header declares 3 vertex, 1 face (at least 37 bytes) but the file holds only 10 bytes after the header"
setup() {
  printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0123456789' > t.ply
  for i in 0 1 2; do printf '0 0 %s\n1 0 0\n0 1 0\n0 0 1\n' "$i" > s$i.particles; done
  printf '<point_files>s0.particles s1.particles s2.particles</point_files>\n<template_mesh>t.ply</template_mesh>\n<output_dir>out</output_dir>\n' > analysis.xml
}
run_case() { "$BIN/pssm-analyze" analysis.xml --validate; }
