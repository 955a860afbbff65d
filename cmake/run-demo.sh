#!/usr/bin/env bash
# The main job end to end on the built-in default cohort, into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/build.sh
bash Examples/default/run.sh out
