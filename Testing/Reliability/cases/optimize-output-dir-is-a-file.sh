# An <output_dir> that is a file: exit 1 late; now exit 2 before any work.
expect="output directory '$W/out' exists and is not a directory"
setup() { copy_dts 0 1 && echo x > out && printf '<inputs>e0.nrrd e1.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n<output_dir>out</output_dir>\n' > p.xml; }
run_case() { "$BIN/pssm-optimize" p.xml; }
