# Landmark files whose labels differ between shapes (issue 13): exit 2 naming the file and line, before any work.
expect="$W/l1.csv:3: landmark label 'rom' is not one of the first shape's ($W/l0.csv: tip, rim)"
setup() {
  copy_dts 0 1 && printf 'label,x,y,z\ntip,0,0,10\nrim,10,0,0\n' > l0.csv && printf 'label,x,y,z\ntip,0,0,10\nrom,10,0,0\n' > l1.csv &&
    printf '<inputs>e0.nrrd e1.nrrd</inputs>\n<number_of_particles>8</number_of_particles>\n<output_dir>out</output_dir>\n<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n<landmark_files>l0.csv l1.csv</landmark_files>\n' > p.xml
}
run_case() { "$BIN/pssm-optimize" p.xml; }
