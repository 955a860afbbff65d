# An output path that is not a regular file (here a FIFO; as root, a device node was replaced
# by a regular file the same way): refused before any work.
expect="output distance transform of subject e0 '$W/out/e0_DT.nrrd' exists and is not a regular file (a FIFO)"
setup() { make_segmentations && mkdir out && mkfifo out/e0_DT.nrrd && groom_file; }
run_case() { "$BIN/pssm-groom" g.xml; }
