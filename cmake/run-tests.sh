#!/usr/bin/env bash
# Everything the default test suite needs from a fresh clone: dependencies, build, ctest
# (labels unit + integration; the slow label is excluded: run `ctest --preset slow` for it).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash cmake/build.sh
built=$(date +%s)
echo "build: $((built - start)) s"
ctest --preset default
echo "tests: $(( $(date +%s) - built )) s"
