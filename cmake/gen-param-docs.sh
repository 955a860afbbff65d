#!/usr/bin/env bash
# Regenerate docs/parameters/*.md from the parameter tables compiled into the tools.
# Usage: cmake/gen-param-docs.sh [BIN_DIR] [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/bin}"
out="${2:-$root/docs/parameters}"
mkdir -p "$out"
for t in "$bin"/pssm-*; do
  [ -x "$t" ] || continue
  case "$(basename "$t")" in pssm-bench-*) continue ;; esac
  "$t" --param-docs "$out"
done
