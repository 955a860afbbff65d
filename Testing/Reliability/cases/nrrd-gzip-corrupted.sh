# A gzip-corrupted .nrrd was read (CRC not checked) and groomed with exit 0; now refused.
expect="e1.nrrd: corrupted gzip data ("
setup() {
  copy_dts 0 1
  # overwrite 16 bytes in the middle of the compressed voxels
  local size; size=$(stat -c %s e1.nrrd)
  printf 'corrupted-bytes!' | dd of=e1.nrrd bs=1 seek=$((size / 2)) conv=notrunc status=none
  groom_file
}
run_case() { "$BIN/pssm-groom" g.xml; }
