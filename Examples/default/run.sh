#!/usr/bin/env bash
# The default end-to-end run on the built-in cohort:
#   generate (12 ellipsoids, two groups) -> groom -> optimize -> analyze (HTML report)
# Usage: Examples/default/run.sh [OUT]   (default OUT: out/)
# Parameter files are written into OUT next to the data they name (a batch script would do the same).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
OUT="${1:-out}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-0}"
# PSSM_PARTICLES (default 256): particles per shape

echo "== 1/4 generate: synthetic cohort -> $OUT/cohort"
"$BIN/pssm-generate" "$here/generate.xml" --output-dir "$OUT/cohort" --force --threads "$THREADS"

echo "== 2/4 groom: segmentations -> distance transforms ($OUT/groomed)"
cat > "$OUT/groom.xml" <<XML
<?xml version="1.0" ?>
<groom>
  <input_dir>cohort</input_dir>
  <input_glob>*.nrrd</input_glob>
  <output_dir>groomed</output_dir>
  <steps>
    <binarize/>
    <isolate/>
    <fill_holes/>
    <center/>
    <crop><pad>6</pad></crop>
    <antialias/>
    <distance/>
    <blur><sigma>1</sigma></blur>
    <surface/>
  </steps>
</groom>
XML
"$BIN/pssm-groom" "$OUT/groom.xml" --threads "$THREADS"

echo "== 3/4 optimize: corresponding particles per shape ($OUT/particles)"
{
  echo '<?xml version="1.0" ?>'
  echo "<number_of_particles>${PSSM_PARTICLES:-256}</number_of_particles>"
  echo '<iterations_per_split>150</iterations_per_split>'
  echo '<optimization_iterations>400</optimization_iterations>'
  echo '<starting_regularization>100</starting_regularization>'
  echo '<ending_regularization>0.1</ending_regularization>'
  echo '<relative_weighting>10</relative_weighting>'
  echo '<initial_relative_weighting>0.05</initial_relative_weighting>'
  echo '<procrustes_interval>10</procrustes_interval>'
  echo '<procrustes_scaling>0</procrustes_scaling>'
  echo '<checkpointing_interval>0</checkpointing_interval>'
  echo '<save_init_splits>0</save_init_splits>'
  echo '<output_dir>particles</output_dir>'
  echo '<inputs>'
  (cd "$OUT" && ls groomed/*_DT.nrrd)
  echo '</inputs>'
} > "$OUT/optimize.xml"
"$BIN/pssm-optimize" "$OUT/optimize.xml" --threads "$THREADS"

echo "== 4/4 analyze: PCA, evaluation, group tests, report ($OUT/analysis)"
groups=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="group") g=i; next} {printf "%s ", $g}' "$OUT/cohort/cohort.csv")
{
  echo '<?xml version="1.0" ?>'
  echo '<point_files>'
  (cd "$OUT" && for f in groomed/*_DT.nrrd; do b=$(basename "$f" .nrrd); echo "particles/${b}_world.particles"; done)
  echo '</point_files>'
  echo "<group_ids>$groups</group_ids>"
  echo '<mesh_files>'
  (cd "$OUT" && ls groomed/*_DT.vtk 2>/dev/null || true)
  echo '</mesh_files>'
  echo '<output_dir>analysis</output_dir>'
  # Ground truth (pssm-generate's <name>.particles, in the segmentation's frame) against the local
  # particles (groomed frame); each groom transform maps groomed -> segmentation
  # (docs/algorithms/correspondence-error.md). Only when every shape has its ground-truth file.
  (cd "$OUT" && {
    ok=1
    for f in groomed/*_DT.nrrd; do b=$(basename "$f" _DT.nrrd); [ -f "cohort/$b.particles" ] && [ -f "groomed/${b}_DT.transform.txt" ] || ok=0; done
    if [ "$ok" = 1 ]; then
      echo '<ground_truth_files>'
      for f in groomed/*_DT.nrrd; do echo "cohort/$(basename "$f" _DT.nrrd).particles"; done
      echo '</ground_truth_files>'
      echo '<ground_truth_point_files>'
      for f in groomed/*_DT.nrrd; do echo "particles/$(basename "$f" .nrrd)_local.particles"; done
      echo '</ground_truth_point_files>'
      echo '<ground_truth_transforms>'
      for f in groomed/*_DT.nrrd; do echo "groomed/$(basename "$f" .nrrd).transform.txt"; done
      echo '</ground_truth_transforms>'
    fi
  })
} > "$OUT/analyze.xml"
# meshes are in groomed space, particles in world space: use them only when they exist at all
if ! grep -q '\.vtk' "$OUT/analyze.xml"; then sed -i '/<mesh_files>/,/<\/mesh_files>/d' "$OUT/analyze.xml"; fi
"$BIN/pssm-analyze" "$OUT/analyze.xml" --threads "$THREADS"

echo "== done: open $OUT/analysis/report.html"
