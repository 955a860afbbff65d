# A landmark far from the surface (issue 13): exit 2 naming the file and line, nothing written.
expect="$W/l0.particles:2: landmark '1' is "
setup() {
  copy_dts 0 1 && printf '0 0 0\n500 500 500\n' > l0.particles && cp l0.particles l1.particles &&
    printf '<inputs>e0.nrrd e1.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n<output_dir>out</output_dir>\n<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n<landmark_files>l0.particles l1.particles</landmark_files>\n' > p.xml
}
run_case() { "$BIN/pssm-optimize" p.xml; }
