#!/usr/bin/env bash
# Per-iteration cost of the landmark features (docs/benchmarks.md): from the experiment's
# positions-only particles (coffee-beans.sh OUT), ITERATIONS optimization iterations (no splits,
# point_files) with positions only, geodesic landmark features alone, and features + positions,
# one thread; prints the optimize phase's seconds per iteration and the feature set-up per shape.
# Usage: benchmark.sh OUT [ITERATIONS]
set -euo pipefail
OUT="$(cd "$1" && pwd)"
ITERATIONS="${2:-200}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS=1
# shellcheck source=../common.sh
source "$here/../common.sh"
[ -d "$OUT/positions/particles" ] || { echo "run coffee-beans.sh $OUT positions first" >&2; exit 2; }
for run in positions geodesic geodesic_xyz; do
  dir="$OUT/bench_$run"
  rm -rf "$dir" && mkdir -p "$dir"
  {
    echo '<?xml version="1.0" ?>'
    reference_schedule "$(wc -l < "$(ls "$OUT"/positions/particles/*_DT_local.particles | head -1)")" 0 "$ITERATIONS"
    echo '<opt_criterion>0</opt_criterion>'
    echo '<inputs>'; ls "$OUT"/groomed/*_DT.nrrd; echo '</inputs>'
    echo '<point_files>'; ls "$OUT"/positions/particles/*_DT_local.particles; echo '</point_files>'
    if [ "$run" != positions ]; then
      echo '<use_geodesic_landmark_features>1</use_geodesic_landmark_features>'
      echo '<landmark_files>'; ls "$OUT"/cohort/*.particles; echo '</landmark_files>'
    fi
    [ "$run" = geodesic ] && echo '<use_xyz>0</use_xyz>'
  } > "$dir/optimize.xml"
  /usr/bin/time -f "%e %U %M" -o "$dir/time.txt" "$BIN/pssm-optimize" "$dir/optimize.xml" --threads 1 --verbosity 2 \
    > "$dir/log.txt" 2>&1
  python3 - "$dir" "$run" <<'PY'
import json, re, sys
d, run = sys.argv[1], sys.argv[2]
s = json.load(open(d + "/particles/optimize_summary.json"))
opt = [p for p in s["phases"] if p["name"] == "optimize"][0]
setup = [float(x) for x in re.findall(r"surface features: .*?, ([0-9.eE+-]+) s", open(d + "/log.txt").read())]
wall, cpu, rss = open(d + "/time.txt").read().split()[:3]
per = 1000 * opt["seconds"] / max(1, opt["iterations"])
print(f"| {run} | {opt['iterations']} | {per:.1f} | " +
      (f"{sum(setup) / len(setup):.3f} ({min(setup):.3f}-{max(setup):.3f})" if setup else "-") +
      f" | {float(cpu):.1f} | {float(rss) / 1024:.0f} |")
PY
done
