# An output directory that is a file: exit 1 late; now exit 2 before any work.
expect="output directory output_dir '$W/out' exists and is not a directory"
setup() {
  for i in 0 1 2; do printf '0 0 %s\n1 0 0\n0 1 0\n0 0 1\n' "$i" > s$i.particles; done
  echo x > out
  printf '<point_files>s0.particles s1.particles s2.particles</point_files>\n<report>0</report>\n' > analysis.xml
}
run_case() { "$BIN/pssm-analyze" analysis.xml --output-dir out; }
