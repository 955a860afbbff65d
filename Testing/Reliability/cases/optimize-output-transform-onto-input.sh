# pssm-optimize's <output_transform_file> (in <output_dir>) naming an input distance transform replaced it.
expect="output tag <output_transform_file> '$W/e1.nrrd' would overwrite input tag <inputs> '$W/e1.nrrd'"
setup() {
  copy_dts 0 1
  printf '<inputs>e0.nrrd e1.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n<output_dir>.</output_dir>\n<output_transform_file>e1.nrrd</output_transform_file>\n' > p.xml
}
run_case() { "$BIN/pssm-optimize" p.xml; }
