# Shared by the experiments (nonregular/, landmarks/, time-models/): sourced, with BIN and THREADS set.

# generate_cohort OUT TEMPLATE_XML COUNT [EXTRA_XML]: pssm-generate TEMPLATE_XML with COUNT shapes
# (and EXTRA_XML tags) into OUT/cohort, once.
generate_cohort() {
  local out="$1" template="$2" count="$3" extra="${4:-}"
  [ -f "$out/cohort/cohort.csv" ] && return 0
  { grep -v '^<count>' "$template"
    echo "<count>$count</count>"
    if [ -n "$extra" ]; then echo "$extra"; fi; } > "$out/generate.xml"
  "$BIN/pssm-generate" "$out/generate.xml" --output-dir "$out/cohort" --threads "$THREADS" --quiet
}

# groom_distance_transforms OUT [EXTRA_STEPS]: OUT/cohort/*.nrrd -> OUT/groomed/*_DT.nrrd
# (binarize, pad 4, antialias, distance, then EXTRA_STEPS), once.
groom_distance_transforms() {
  local out="$1" extra="${2:-}"
  [ -d "$out/groomed" ] && return 0
  cat > "$out/groom.xml" <<XML
<?xml version="1.0" ?>
<groom>
  <input_dir>cohort</input_dir>
  <input_glob>*.nrrd</input_glob>
  <output_dir>groomed</output_dir>
  <steps>
    <binarize/>
    <pad>4</pad>
    <antialias/>
    <distance/>
    $extra
  </steps>
</groom>
XML
  "$BIN/pssm-groom" "$out/groom.xml" --threads "$THREADS" --quiet
}

# reference_schedule PARTICLES SPLIT_ITERATIONS OPT_ITERATIONS: the reference's usual schedule
# tags (relative_weighting 10, initial 0.05, regularization 100 -> 0.1, Procrustes every 10
# without scaling), no checkpoints or split files, output_dir particles.
reference_schedule() {
  echo "<number_of_particles>$1</number_of_particles>"
  echo "<iterations_per_split>$2</iterations_per_split>"
  echo "<optimization_iterations>$3</optimization_iterations>"
  echo '<starting_regularization>100</starting_regularization>'
  echo '<ending_regularization>0.1</ending_regularization>'
  echo '<relative_weighting>10</relative_weighting>'
  echo '<initial_relative_weighting>0.05</initial_relative_weighting>'
  echo '<procrustes_interval>10</procrustes_interval>'
  echo '<procrustes_scaling>0</procrustes_scaling>'
  echo '<checkpointing_interval>0</checkpointing_interval>'
  echo '<save_init_splits>0</save_init_splits>'
  echo '<output_dir>particles</output_dir>'
}
