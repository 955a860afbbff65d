# A 10 MB <sphere_radii> list (1000000 radii) took 1.8 GB and minutes to validate (every sphere
# was drawn); now the radii count is refused by the cross-check before drawing (about 140 MB, 4 s).
expect="p.xml:2: tag <sphere_radii> lists 1000000 radii, more than the limit of 100000 shapes (<count>)"
setup() { { printf '<family>sphere</family>\n<sphere_radii>'; yes 12.345678 | head -n 1000000 | tr '\n' ' '; printf '</sphere_radii>\n'; } > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --validate --output-dir out; }
