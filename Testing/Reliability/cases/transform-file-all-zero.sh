# An all-zero transform file gave all-zero world particles; now refused naming the file.
expect="z.transform.txt: the transform has an all-zero 3x3 part (it would map every point to one point)"
setup() {
  for s in a b; do printf '0 0 0\n1 0 0\n0 1 0\n' > $s.particles; printf '0 0 0\n1 0 0\n0 1 0\n' > $s.truth.particles; done
  printf '1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n' > a.transform.txt
  printf '0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 0\n' > z.transform.txt
}
run_case() { "$BIN/pssm-analyze" --correspondence-error --particles a.particles b.particles --ground-truth a.truth.particles b.truth.particles --ground-truth-transforms a.transform.txt z.transform.txt --output-dir out; }
