#!/usr/bin/env bash
# Grooming benchmark (not a test): wall time and peak memory of pssm-groom on the reference
# system's real data, the 30 unprepped ellipsoids (native groom file) and the 10 tori
# (torus.groom.xml unchanged, on a copy). Prints one line per cohort.
#   Testing/Benchmarks/groom/run.sh [TOOL_DIR] [DATA_DIR] [THREADS]
# TOOL_DIR defaults to build/bin, DATA_DIR to Testing/data/reference/shapeworks.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(cd "$here/../../.." && pwd)"
tools="$(cd "${1:-$src/build/bin}" && pwd)"
data="$(cd "${2:-$src/Testing/data/reference/shapeworks}" && pwd)"
threads="${3:-0}"
groom="$tools/pssm-groom"
[ -x "$groom" ] || { echo "run.sh: $groom not found (build pssm-groom first)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "run.sh: /usr/bin/time missing (Debian package 'time')" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

measure() {  # label, directory, report (relative to directory), command...
  local label="$1" dir="$2" report="$3"
  shift 3
  (cd "$dir" && /usr/bin/time -v "$@" >"$work/$label.out" 2>"$work/$label.time") || {
    echo "run.sh: $label failed:" >&2
    cat "$work/$label.time" >&2
    exit 1
  }
  local wall rss
  wall=$(grep "Elapsed (wall clock)" "$work/$label.time" | awk '{print $NF}')
  rss=$(grep "Maximum resident set size" "$work/$label.time" | awk '{print $NF}')
  printf '%-12s subjects %3s  wall %10s (h:mm:ss)  peak RSS %8.1f MiB  threads %s  cores %s\n' \
    "$label" "$(grep -c ',ok,' "$dir/$report" || true)" "$wall" \
    "$(echo "$rss / 1024" | bc -l)" "$threads" "$(nproc)"
}

# 30 ellipsoids (soft values in [0, 1]: thresholded at 0.5), native format.
mkdir -p "$work/ellipsoids"
cat >"$work/ellipsoids/groom.xml" <<XML
<groom>
  <input_dir>$data/ellipsoids/Ellipsoids_UnPrepped</input_dir>
  <output_dir>out</output_dir>
  <steps>
    <binarize><threshold>0.5</threshold></binarize> <isolate/> <fill_holes/> <center/> <crop><pad>5</pad></crop>
    <antialias/> <distance/> <blur><sigma>auto</sigma></blur>
    <surface><target_vertices>3000</target_vertices></surface>
  </steps>
</groom>
XML
measure ellipsoids "$work/ellipsoids" out/groom_report.csv "$groom" -q --threads "$threads" groom.xml
# 10 tori: the reference's own groom file and tool list.
cp -r "$data/torus" "$work/torus"
chmod -R u+w "$work/torus"
measure tori "$work/torus" groom_report.csv "$groom" -q --threads "$threads" torus.groom.xml isolate hole_fill center auto_crop \
  antialias fastmarching blur
