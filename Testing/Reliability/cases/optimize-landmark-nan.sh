# A NaN coordinate in a landmark file (issue 13): exit 2 naming the file and line, before any work.
expect="$W/l1.particles:2: non-finite coordinate 'nan'"
setup() {
  copy_dts 0 1 && printf '0 0 10\n10 0 0\n' > l0.particles && printf '0 0 10\nnan 0 0\n' > l1.particles &&
    printf '<inputs>e0.nrrd e1.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n<output_dir>out</output_dir>\n<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n<landmark_files>l0.particles l1.particles</landmark_files>\n' > p.xml
}
run_case() { "$BIN/pssm-optimize" p.xml; }
