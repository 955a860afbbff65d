#!/usr/bin/env bash
# Chapter 6's coffee-bean experiment (issue 13, item 5; docs/experiments/landmarks.md): 10 two-slot
# coffee beans (pssm-generate; landmarks: 3 on each slot floor, 1 on the ridge), 1024 particles on
# the groomed distance transforms:
#   positions   (a) positions only (the original formulation);
#   fixed       (b) positions with the 7 landmarks as fixed particles: (a)'s particles with their
#                   first 7 replaced by the landmarks (fixed_landmarks), optimized again;
#   geodesic    (c) geodesic distances to the 7 landmarks alone (use_xyz 0);
#   geodesic_xyz    (c) with the positions too.
# table.py measures each run's mean shape against the mean generating shape and the spread of
# points that were not landmarks (other slot-floor and ridge points) after mapping through the
# correspondences; pssm-analyze's report has the mean shape and the modes.
# Usage: Examples/experiments/landmarks/coffee-beans.sh [OUT] [RUNS]
# Environment: PSSM_BIN, PSSM_THREADS, PSSM_PARTICLES (1024), PSSM_SPLIT_ITERATIONS (200),
# PSSM_OPT_ITERATIONS (1000), PSSM_COUNT (10).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
OUT="${1:-out-landmark-beans}"
RUNS="${2:-positions fixed geodesic geodesic_xyz}"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-0}"
PARTICLES="${PSSM_PARTICLES:-1024}"
SPLIT_ITERATIONS="${PSSM_SPLIT_ITERATIONS:-200}"
OPT_ITERATIONS="${PSSM_OPT_ITERATIONS:-1000}"
COUNT="${PSSM_COUNT:-10}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
# shellcheck source=../common.sh
source "$here/../common.sh"

echo "== generate: $COUNT two-slot coffee beans with landmarks"
generate_cohort "$OUT" "$root/Testing/Generate/data/dissertation/coffee_beans_two_slots.xml" "$COUNT"

echo "== groom: distance transforms"
groom_distance_transforms "$OUT"

schedule() {
  reference_schedule "$PARTICLES" "$SPLIT_ITERATIONS" "$OPT_ITERATIONS"
  echo '<inputs>'; (cd "$OUT" && ls "$PWD"/groomed/*_DT.nrrd); echo '</inputs>'
}

landmarks() { echo '<landmark_files>'; (cd "$OUT" && ls "$PWD"/cohort/*.particles); echo '</landmark_files>'; }

optimize() {
  local name="$1" dir="$OUT/$1"
  echo "== optimize $name"
  /usr/bin/time -f "%e %U %M" -o "$dir/time.txt" "$BIN/pssm-optimize" "$dir/optimize.xml" --threads "$THREADS" \
    --verbosity 2 > "$dir/log.txt" 2>&1
  {
    echo '<?xml version="1.0" ?>'
    echo '<point_files>'
    (cd "$dir" && ls particles/*_world.particles)
    echo '</point_files>'
    echo '<output_dir>analysis</output_dir>'
  } > "$dir/analyze.xml"
  "$BIN/pssm-analyze" "$dir/analyze.xml" --threads "$THREADS" --quiet || echo "(pssm-analyze failed for $name)"
}

for r in $RUNS; do
  dir="$OUT/$r"
  mkdir -p "$dir"
  case "$r" in
    positions) { echo '<?xml version="1.0" ?>'; schedule; } > "$dir/optimize.xml" ;;
    geodesic) { echo '<?xml version="1.0" ?>'; schedule; echo '<use_geodesic_landmark_features>1</use_geodesic_landmark_features>';
                echo '<use_xyz>0</use_xyz>'; landmarks; } > "$dir/optimize.xml" ;;
    geodesic_xyz) { echo '<?xml version="1.0" ?>'; schedule; echo '<use_geodesic_landmark_features>1</use_geodesic_landmark_features>';
                    landmarks; } > "$dir/optimize.xml" ;;
    fixed)
      # (a)'s final local particles with rows 0..6 replaced by the landmarks, which stay fixed
      [ -d "$OUT/positions/particles" ] || { echo "run 'positions' first" >&2; exit 2; }
      mkdir -p "$dir/start"
      fl=""
      for lm in "$OUT"/cohort/*.particles; do
        stem="$(basename "$lm" .particles)"
        { cat "$lm"; tail -n +8 "$OUT/positions/particles/${stem}_DT_local.particles"; } > "$dir/start/$stem.particles"
      done
      n=$(ls "$OUT"/cohort/*.particles | wc -l)
      for ((d = 0; d < n; d++)); do for i in 0 1 2 3 4 5 6; do fl="$fl $d $i"; done; done
      { echo '<?xml version="1.0" ?>'; schedule; echo "<fixed_landmarks>$fl</fixed_landmarks>";
        echo '<point_files>'; ls "$dir"/start/*.particles; echo '</point_files>'; } > "$dir/optimize.xml" ;;
    *) echo "unknown run $r" >&2; exit 2 ;;
  esac
  optimize "$r"
done

python3 "$here/table.py" "$OUT" $RUNS --pictures "$OUT/pictures"
