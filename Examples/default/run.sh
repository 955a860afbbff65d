#!/usr/bin/env bash
# Default end-to-end run: generate a synthetic cohort into OUT (default: out/).
# Later stages (groom -> optimize -> analyze -> report) are appended as they land.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
OUT="${1:-out}"
BIN="$root/build/bin"
mkdir -p "$OUT"
if [ -x "$BIN/pssm-generate" ]; then
  "$BIN/pssm-generate" "$here/generate.xml" --output-dir "$OUT/cohort"
fi
echo "results in $OUT"
