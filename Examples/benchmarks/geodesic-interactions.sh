#!/usr/bin/env bash
# Benchmark (issue 12, item 4; docs/benchmarks.md "Geodesic interactions"): the same optimization
# of 4 one-slot coffee beans with Euclidean and with geodesic particle interactions, on image
# domains (groomed distance transforms) and on mesh domains (the generated surfaces), at 1024 and
# 4096 particles. Prints, per run: wall and CPU seconds of the whole run (geodesic table set-up
# included), the optimization phase's CPU µs per shape·particle·iteration, the table's set-up
# time, vertices and memory per shape, and the peak RSS; then the geodesic/Euclidean ratios.
# Usage: Examples/benchmarks/geodesic-interactions.sh [OUT] [PARTICLE COUNTS]   (default: out-bench-geodesics "1024 4096")
# Environment: PSSM_BIN, PSSM_THREADS (default 1: CPU time = work), PSSM_SPLIT_ITERATIONS (20),
# PSSM_OPT_ITERATIONS (100).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
OUT="${1:-out-bench-geodesics}"
COUNTS="${2:-1024 4096}"
BIN="${PSSM_BIN:-$root/build/bin}"
THREADS="${PSSM_THREADS:-1}"
SPLIT_ITERATIONS="${PSSM_SPLIT_ITERATIONS:-20}"
OPT_ITERATIONS="${PSSM_OPT_ITERATIONS:-100}"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"

if [ ! -f "$OUT/cohort/cohort.csv" ]; then
  { grep -v '^<count>' "$root/Testing/Generate/data/dissertation/coffee_beans_one_slot.xml"
    echo '<count>4</count><write_meshes>1</write_meshes><mesh_extension>.ply</mesh_extension>'; } > "$OUT/generate.xml"
  "$BIN/pssm-generate" "$OUT/generate.xml" --output-dir "$OUT/cohort" --quiet
fi
if [ ! -d "$OUT/groomed" ]; then
  cat > "$OUT/groom.xml" <<XML
<?xml version="1.0" ?>
<groom><input_dir>cohort</input_dir><input_glob>*.nrrd</input_glob><output_dir>groomed</output_dir>
<steps><binarize/><pad>4</pad><antialias/><distance/></steps></groom>
XML
  "$BIN/pssm-groom" "$OUT/groom.xml" --quiet
fi

printf "%-6s %-6s %-9s %8s %8s %12s %9s %9s %8s %9s\n" particles domain distance wall_s cpu_s opt_cpu_us/spi \
  table_s vertices MiB/shape rss_MiB
for P in $COUNTS; do
  for kind in image mesh; do
    for mode in euclidean geodesic; do
      dir="$OUT/p$P-$kind-$mode"
      mkdir -p "$dir"
      {
        echo '<?xml version="1.0" ?>'
        echo "<number_of_particles>$P</number_of_particles>"
        echo "<iterations_per_split>$SPLIT_ITERATIONS</iterations_per_split>"
        echo "<optimization_iterations>$OPT_ITERATIONS</optimization_iterations>"
        echo '<procrustes_scaling>0</procrustes_scaling><checkpointing_interval>0</checkpointing_interval>'
        echo '<save_init_splits>0</save_init_splits><output_dir>particles</output_dir>'
        [ "$mode" = geodesic ] && echo '<geodesics_enabled>1</geodesics_enabled>'
        echo '<inputs>'
        if [ "$kind" = image ]; then ls "$OUT"/groomed/*_DT.nrrd; else ls "$OUT"/cohort/*.ply; fi
        echo '</inputs>'
      } > "$dir/optimize.xml"
      /usr/bin/time -f "%e %U %M" -o "$dir/time.txt" "$BIN/pssm-optimize" "$dir/optimize.xml" --threads "$THREADS" --quiet
      python3 - "$dir" "$P" <<'PY'
import json, sys
d, P = sys.argv[1], int(sys.argv[2])
s = json.load(open(d + "/particles/optimize_summary.json"))
wall, user, rss = open(d + "/time.txt").read().split()[:3]
opt = [p for p in s["phases"] if p["name"].startswith("optimize")]
shapes = s["shapes"]
# the optimization phase's wall seconds with one thread = its CPU seconds
us = 1e6 * sum(p["seconds"] for p in opt) / max(1, sum(p["iterations"] for p in opt)) / (shapes * P)
g = s.get("geodesics", [])
kind = "image" if "_DT.nrrd" in open(d + "/optimize.xml").read() else "mesh"
mode = "geodesic" if g else "euclidean"
table = sum(x["build_seconds"] for x in g)
verts = max((x["vertices"] for x in g), default=0)
mib = max((x["lookup_mib"] for x in g), default=0.0)
print(f"{P:<6d} {kind:<6s} {mode:<9s} {float(wall):8.1f} {float(user):8.1f} {us:12.2f} {table:9.2f} {verts:9d} {mib:8.1f} {float(rss)/1024:9.0f}")
json.dump({"particles": P, "kind": kind, "mode": mode, "wall": float(wall), "cpu": float(user), "us": us,
           "table": table, "vertices": verts, "mib": mib, "rss": float(rss) / 1024}, open(d + "/bench.json", "w"))
PY
    done
  done
done
python3 - "$OUT" $COUNTS <<'PY'
import json, sys
out, counts = sys.argv[1], sys.argv[2:]
print("\nratios geodesic / Euclidean (same run, same machine, one after the other):")
print("particles domain  whole-run CPU  optimization us/spi")
for P in counts:
    for kind in ("image", "mesh"):
        e = json.load(open(f"{out}/p{P}-{kind}-euclidean/bench.json"))
        g = json.load(open(f"{out}/p{P}-{kind}-geodesic/bench.json"))
        print(f"{P:<9s} {kind:<7s} {g['cpu'] / e['cpu']:13.2f} {g['us'] / e['us']:20.2f}")
    e = json.load(open(f"{out}/p{P}-image-euclidean/bench.json"))
    m = json.load(open(f"{out}/p{P}-mesh-euclidean/bench.json"))
    print(f"{P:<9s} mesh/image (Euclidean) optimization us/spi {m['us'] / e['us']:.2f}")
PY
