#!/usr/bin/env bash
# Slow check of the coffee-bean experiment (docs/experiments/nonregular.md) at a reduced size
# (6 beans, 512 particles, image domains): with surface normals + geodesic interactions the
# variance outside the two dominant modes is lower than with positions only, and no interaction
# reaches across the slot at the end (a positions-only run has such interactions).
# Usage: nonregular-check.sh BIN_DIR WORK_DIR
set -euo pipefail
BIN="$1"; WORK="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
rm -rf "$WORK"
PSSM_BIN="$BIN" PSSM_COUNT=6 PSSM_PARTICLES=512 PSSM_SPLIT_ITERATIONS=100 PSSM_OPT_ITERATIONS=300 \
  bash "$root/Examples/experiments/nonregular/coffee-beans.sh" "$WORK" "image_positions image_geodesic_normals" \
  | tee "$WORK.table.txt"
python3 "$root/Examples/experiments/nonregular/table.py" "$WORK" image_positions image_geodesic_normals --check
