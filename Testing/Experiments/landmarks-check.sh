#!/usr/bin/env bash
# Slow check of the landmark coffee-bean experiment (docs/experiments/landmarks.md) at a reduced size
# (6 two-slot beans, 512 particles): with geodesic distances to the landmarks as features the mean
# shape has both slots, and the landmarks and the unseen slot and ridge points spread less across
# the ensemble than with positions only.
# Usage: landmarks-check.sh BIN_DIR WORK_DIR
set -euo pipefail
BIN="$1"; WORK="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
rm -rf "$WORK"
PSSM_BIN="$BIN" PSSM_COUNT=6 PSSM_PARTICLES=512 PSSM_SPLIT_ITERATIONS=100 PSSM_OPT_ITERATIONS=300 \
  bash "$root/Examples/experiments/landmarks/coffee-beans.sh" "$WORK" "positions geodesic" | tee "$WORK.table.txt"
python3 "$root/Examples/experiments/landmarks/table.py" "$WORK" positions geodesic --check
