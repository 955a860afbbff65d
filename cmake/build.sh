#!/usr/bin/env bash
# Install dependencies (Debian packages), configure and build ParticleSSM (Release, build/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/install-deps.sh
export CCACHE_BASEDIR="$PWD"
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
