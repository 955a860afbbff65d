#!/usr/bin/env bash
# Side by side with the reference optimizer on the anchor ellipsoids (issue 14, item 3):
# Testing/data/anchor-ellipsoids (10 groomed 80^3 ellipsoids, the reference's params.xml, its
# particles and its measured CPU time) run through pssm-optimize with 128 and 512 particles (the
# params.xml otherwise unchanged). Prints, per run, the CPU time (user + system, all threads) per
# shape·particle·iteration (CPU / (10 shapes x final particles x iterations run), the reference's
# figure computed the same way from its README) and the quality figures of OptimizeAnchorTests next to the reference's.
#
# usage: Examples/benchmarks/anchor-side-by-side.sh [reference-optimizer-executable]
#   With the executable (e.g. ShapeWorks' `shapeworks`; its arguments before the parameter file
#   in REF_ARGS, default "optimize --name"), the reference runs on the same copies, interleaved
#   with ParticleSSM (ours 128, reference 128, ours 512, reference 512), and its figures are
#   measured the same way. Without it, the reference row of 128 particles is the data README's.
# environment: ROOT (the repository, default this script's), BUILD (default $ROOT/build), OPTIMIZE (the pssm-optimize to time, default
#   $BUILD/bin/pssm-optimize), PARTICLES (default "128 512"), THREADS (default 2), KEEP=1 keeps the
#   work folder.
set -euo pipefail
root=${ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${BUILD:-$root/build}
data=$root/Testing/data/anchor-ellipsoids
ref=${1:-}
ref_args=${REF_ARGS:-optimize --name}
threads=${THREADS:-2}
optimize=${OPTIMIZE:-$build/bin/pssm-optimize}
work=$(mktemp -d /tmp/pssm-anchor-XXXXXX)
[ "${KEEP:-0}" = 1 ] || trap 'rm -rf "$work"' EXIT
for tool in "$optimize" "$build/bin/pssm-bench-anchor-measure"; do
  [ -x "$tool" ] || { echo "missing $tool (build first)" >&2; exit 2; }
done

prepare() {  # folder, particles
  mkdir -p "$1"
  cp -r "$data/dt" "$1/dt"
  sed "s|<number_of_particles>128</number_of_particles>|<number_of_particles>$2</number_of_particles>|" \
    "$data/params.xml" > "$1/params.xml"
}

# cpu seconds (user + system of the process and its children) of the command, into $cpu
timed() {
  /usr/bin/time -o "$work/last.time" -f "%U %S %e" "$@" > "$work/last.log" 2>&1 || { cat "$work/last.log" >&2; return 1; }
  cpu=$(tail -1 "$work/last.time" | awk '{printf "%.1f", $1 + $2}')
  wall=$(tail -1 "$work/last.time" | awk '{printf "%.1f", $3}')
}

rows=()
row() {  # label particles cpu wall iterations figures
  local per
  per=$(awk -v c="$3" -v n="$2" -v it="$5" 'BEGIN { printf "%.2f", 1e6 * c / (10 * n * it) }')
  rows+=("$(printf "| %-22s | %4s | %7s | %7s | %5s | %6s | %s |" "$1" "$2" "$3" "$4" "$5" "$per" "$6")")
}

figures() {  # dt folder, particle folder -> "outside | cv | dt"
  "$build/bin/pssm-bench-anchor-measure" "$1" "$2" |
    awk '{ printf "%.3f%% | %.4f | %.4f", $2, $4, $6 }'
}

for n in ${PARTICLES:-128 512}; do
  prepare "$work/pssm-$n" "$n"
  ( cd "$work/pssm-$n" && timed "$optimize" --threads "$threads" -q params.xml &&
    echo "$cpu $wall" > "$work/pssm-$n.time" ) || { echo "pssm-optimize failed ($n particles)" >&2; exit 1; }
  read -r cpu wall < "$work/pssm-$n.time"
  its=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["total_iterations"])' \
    "$work/pssm-$n/out/optimize_summary.json")
  row "ParticleSSM" "$n" "$cpu" "$wall" "$its" "$(figures "$work/pssm-$n/dt" "$work/pssm-$n/out")"
  if [ -n "$ref" ]; then
    prepare "$work/ref-$n" "$n"
    # shellcheck disable=SC2086
    ( cd "$work/ref-$n" && timed "$ref" $ref_args params.xml && echo "$cpu $wall" > "$work/ref-$n.time" ) ||
      { echo "the reference optimizer failed ($n particles)" >&2; exit 1; }
    read -r cpu wall < "$work/ref-$n.time"
    refits=$(( ( $(awk -v n="$n" 'BEGIN { r = 0; c = 1; while (c < n) { c *= 2; r++ } print r }') ) * 1000 + 1000 ))
    row "reference (this run)" "$n" "$cpu" "$wall" "$refits" "$(figures "$work/ref-$n/dt" "$work/ref-$n/out")"
  elif [ "$n" = 128 ]; then
    rows+=("| reference (data README) |  128 | 66–90 | 42–59 |  8000 | 6.4–8.8 (16–18 quoted) | $(figures "$data/dt" "$data/reference-out") |")
  fi
done

echo "anchor ellipsoids, 10 shapes, threads $threads, $(date -u +%Y-%m-%dT%H:%MZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| optimizer | particles | CPU s | wall s | iterations run | CPU µs / shape·particle·iteration | outside 2 modes | spacing CV | mean \|DT\| |"
echo "|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
