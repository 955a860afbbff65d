# 100001 <sphere_radii> passed the documented limit of 100000 shapes.
expect="p.xml:2: tag <sphere_radii> lists 100001 radii, more than the limit of 100000 shapes (<count>)"
setup() { { printf '<family>sphere</family>\n<sphere_radii>'; seq -s ' ' 1 100001; printf '</sphere_radii>\n'; } > p.xml; }
run_case() { "$BIN/pssm-generate" p.xml --validate --output-dir out; }
