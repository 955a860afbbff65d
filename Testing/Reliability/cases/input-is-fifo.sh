# An input that is a FIFO (or a directory, or a device) was reported as "does not exist".
expect="p.xml:1: tag <inputs>: input file '$W/e0.nrrd' is not a regular file (a FIFO)"
setup() { mkfifo e0.nrrd && printf '<inputs>e0.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n' > p.xml; }
run_case() { "$BIN/pssm-optimize" p.xml --validate; }
