# --threads far above any machine's cores: OpenMP's runtime segfaulted; now a usage error.
expect="--threads: Value 100000 not in range 0 to 1024"
setup() { echo "" > p.xml; }
run_case() { "$BIN/$ARG" p.xml --threads 100000; }
