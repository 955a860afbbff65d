#!/usr/bin/env bash
# Issue 9, the rigid-motion case (docs/algorithms/optimizer.md, "Initial alignment"): the 15-shape
# fingers cohort (2D or 3D, Testing/Generate/data/fingers_{2d,3d}.xml), groomed (binarize, isolate,
# fill_holes, antialias, distance, blur auto); every second groomed distance transform turned by
# 90 degrees about z and shifted by (40, 25[, 5]) mm (turn.py: an exact voxel permutation, with the
# turned -> groomed map for the ground truth); then pssm-optimize with the issue's parameters
# (500 iterations per split, 1000 optimization iterations, relative weighting 10, initial 0.05,
# Procrustes with scaling) on the unmoved and the moved cohort, without and with initial_alignment.
# Prints per run the correspondence error (pssm-analyze --correspondence-error) and the coverage
# of every phase (optimize_summary.json).
# Usage: Examples/experiments/correspondence/fingers-rigid-motion.sh [OUT] [2d|3d] [PARTICLES]
# Environment: PSSM_BIN (default build/bin), PSSM_THREADS (default 2).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
OUT="${1:-out-fingers-rigid}"
DIM="${2:-2d}"
PARTICLES="${3:-64}"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-2}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
shift_mm="40 25"
[ "$DIM" = 3d ] && shift_mm="40 25 5"

if [ ! -f "$OUT/cohort/cohort.csv" ]; then
  "$BIN/pssm-generate" "$root/Testing/Generate/data/fingers_$DIM.xml" --output-dir "$OUT/cohort" --force \
    --threads "$THREADS" --quiet
fi
if [ ! -d "$OUT/groomed" ]; then
  cat > "$OUT/groom.xml" <<XML
<?xml version="1.0" ?>
<groom>
  <input_dir>cohort</input_dir>
  <input_glob>*.nrrd</input_glob>
  <output_dir>groomed</output_dir>
  <steps><binarize/><isolate/><fill_holes/><antialias/><distance/><blur><sigma>auto</sigma></blur></steps>
</groom>
XML
  "$BIN/pssm-groom" "$OUT/groom.xml" --threads "$THREADS" --quiet
fi
if [ ! -d "$OUT/moved" ]; then
  mkdir -p "$OUT/moved"
  k=0
  for f in "$OUT"/groomed/*_DT.nrrd; do
    b=$(basename "$f" .nrrd)
    if [ $((k % 2)) = 1 ]; then
      grep -q '^1 0 0 0' "$OUT/groomed/$b.transform.txt" || { echo "$b: groom transform is not the identity" >&2; exit 1; }
      python3 "$here/turn.py" "$f" "$OUT/moved/$b.nrrd" "$OUT/moved/$b.transform.txt" $shift_mm
    else
      cp "$f" "$OUT/groomed/$b.transform.txt" "$OUT/moved/"
    fi
    k=$((k + 1))
  done
fi

run() {  # name, dt folder, extra tags
  local name=$1 dir=$2 extra=$3
  {
    echo '<?xml version="1.0" ?>'
    echo "<number_of_particles>$PARTICLES</number_of_particles>"
    echo '<iterations_per_split>500</iterations_per_split><optimization_iterations>1000</optimization_iterations>'
    echo '<relative_weighting>10</relative_weighting><initial_relative_weighting>0.05</initial_relative_weighting>'
    echo '<procrustes_scaling>1</procrustes_scaling><checkpointing_interval>0</checkpointing_interval>'
    echo "<save_init_splits>0</save_init_splits><output_dir>$name</output_dir>$extra"
    echo '<inputs>'; (cd "$OUT" && ls "$dir"/*_DT.nrrd); echo '</inputs>'
  } > "$OUT/$name.xml"
  (cd "$OUT" && "$BIN/pssm-optimize" "$name.xml" --threads "$THREADS" --quiet)
  local err cov
  err=$("$BIN/pssm-analyze" --correspondence-error --particles "$OUT/$name" --ground-truth "$OUT/cohort" \
    --ground-truth-transforms "$OUT/$dir" -o "$OUT/$name/correspondence" --threads "$THREADS" | grep median)
  cov=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(' '.join('%.2f' % p['coverage'] for p in d['phases']))" \
    "$OUT/$name/optimize_summary.json")
  echo "$name: $err"
  echo "  coverage per phase (splits, then optimize): $cov"
}
run unmoved groomed ""
run unmoved_aligned groomed "<initial_alignment>1</initial_alignment>"
run moved moved ""
run moved_aligned moved "<initial_alignment>1</initial_alignment>"
