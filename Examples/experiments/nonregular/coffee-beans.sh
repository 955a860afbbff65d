#!/usr/bin/env bash
# Chapter 5's coffee-bean experiment (issue 12, item 5; docs/experiments/nonregular.md):
# 10 one-slot coffee beans (pssm-generate), 1024 particles, positions only vs surface normals +
# geodesic interactions, on image domains (groomed distance transforms) and on mesh domains (the
# generated surfaces). For each run: the fraction of the variance outside the two dominant modes
# (the cohort varies in slot position and width), the interactions across the slot at the end,
# time and memory; pssm-analyze's report has the mean shape and the modes.
# Usage: Examples/experiments/nonregular/coffee-beans.sh [OUT] [RUNS]
#   RUNS: space-separated subset of "image_positions image_geodesic_normals mesh_positions
#   mesh_geodesic_normals" (default: all four), and image_geodesic / image_normals (one term each).
# Environment: PSSM_BIN, PSSM_THREADS, PSSM_PARTICLES (1024), PSSM_SPLIT_ITERATIONS (200),
# PSSM_OPT_ITERATIONS (600), PSSM_COUNT (10).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
OUT="${1:-out-coffee-beans}"
RUNS="${2:-image_positions image_geodesic_normals mesh_positions mesh_geodesic_normals}"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-0}"
PARTICLES="${PSSM_PARTICLES:-1024}"
SPLIT_ITERATIONS="${PSSM_SPLIT_ITERATIONS:-200}"
OPT_ITERATIONS="${PSSM_OPT_ITERATIONS:-600}"
COUNT="${PSSM_COUNT:-10}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
# shellcheck source=../common.sh
source "$here/../common.sh"

echo "== generate: $COUNT one-slot coffee beans (segmentations and .ply surfaces)"
generate_cohort "$OUT" "$root/Testing/Generate/data/dissertation/coffee_beans_one_slot.xml" "$COUNT" '<write_meshes>1</write_meshes><mesh_extension>.ply</mesh_extension>'

echo "== groom: distance transforms"
groom_distance_transforms "$OUT"

run() {
  local name="$1" kind="$2" extra="$3"
  local dir="$OUT/$name"
  mkdir -p "$dir"
  {
    echo '<?xml version="1.0" ?>'
    reference_schedule "$PARTICLES" "$SPLIT_ITERATIONS" "$OPT_ITERATIONS" | grep -v '<output_dir>'
    echo '<geodesic_shortcut_report>1</geodesic_shortcut_report>'
    echo "$extra"
    echo '<output_dir>particles</output_dir>'
    echo '<inputs>'
    if [ "$kind" = image ]; then (cd "$OUT" && ls "$PWD"/groomed/*_DT.nrrd); else (cd "$OUT" && ls "$PWD"/cohort/*.ply); fi
    echo '</inputs>'
  } > "$dir/optimize.xml"
  echo "== optimize $name"
  /usr/bin/time -f "%e %U %M" -o "$dir/time.txt" "$BIN/pssm-optimize" "$dir/optimize.xml" --threads "$THREADS" --quiet
  {
    echo '<?xml version="1.0" ?>'
    echo '<point_files>'
    (cd "$dir" && ls particles/*_world.particles)
    echo '</point_files>'
    echo '<output_dir>analysis</output_dir>'
  } > "$dir/analyze.xml"
  "$BIN/pssm-analyze" "$dir/analyze.xml" --threads "$THREADS" --quiet
}

for r in $RUNS; do
  case "$r" in
    image_positions) run "$r" image "" ;;
    image_geodesic_normals) run "$r" image "<geodesics_enabled>1</geodesics_enabled><normal_entropy>1</normal_entropy>" ;;
    image_geodesic) run "$r" image "<geodesics_enabled>1</geodesics_enabled>" ;;
    image_normals) run "$r" image "<normal_entropy>1</normal_entropy>" ;;
    mesh_positions) run "$r" mesh "" ;;
    mesh_geodesic_normals) run "$r" mesh "<geodesics_enabled>1</geodesics_enabled><normal_entropy>1</normal_entropy>" ;;
    *) echo "unknown run $r" >&2; exit 2 ;;
  esac
done

python3 "$here/table.py" "$OUT" $RUNS
