# A list tag of more than 1000000 values is refused (validation memory stays linear).
expect="p.xml:1: tag <mode_sigmas> lists 1000001 values, more than the limit of 1000000"
setup() { { printf '<mode_sigmas>'; yes 1 | head -n 1000001 | tr '\n' ' '; printf '</mode_sigmas>\n<point_files>a.particles</point_files>\n'; } > p.xml && printf '0 0 0\n' > a.particles; }
run_case() { "$BIN/pssm-analyze" p.xml --validate; }
