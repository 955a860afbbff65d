# <size>100000</size>: exit 1 with std::bad_alloc; now refused with the estimate, naming the tag.
expect="tag <size>: an image grid of 100000x100000x100000 voxels: needs about"
setup() { printf '<family>sphere</family>\n<size>100000</size>\n' > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --output-dir out; }
