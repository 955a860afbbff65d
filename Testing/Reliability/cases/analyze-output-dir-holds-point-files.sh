# pssm-analyze's output_dir holding one of its point_files (its mean_shape.particles, say) overwrote it.
expect="output directory output_dir '$W' holds input tag <point_files> '$W/s0.particles'"
setup() {
  for i in 0 1; do printf '0 0 %s\n1 0 0\n0 1 0\n0 0 1\n' "$i" > s$i.particles; done
  printf '0 0 3\n1 0 0\n0 1 0\n0 0 1\n' > mean_shape.particles
  printf '<point_files>s0.particles s1.particles mean_shape.particles</point_files>\n<output_dir>.</output_dir>\n<report>0</report>\n' > analysis.xml
}
run_case() { "$BIN/pssm-analyze" analysis.xml; }
