# A subject's transform path that is a directory: groom wrote every output, then failed.
expect="output transform of subject e1 '$W/out/e1_DT.transform.txt' exists and is not a regular file (a directory)"
setup() { make_segmentations && mkdir -p out/e1_DT.transform.txt && groom_file; }
run_case() { "$BIN/pssm-groom" g.xml; }
