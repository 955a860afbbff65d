# <spacing>1e-6</spacing>: exit 1 with std::bad_alloc; now refused in --validate too, naming the tag.
expect="tag <spacing>: an image grid of 32000010x32000010x32000010 voxels: needs about"
setup() { printf '<family>sphere</family>\n<spacing>1e-6</spacing>\n' > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --output-dir out --validate; }
