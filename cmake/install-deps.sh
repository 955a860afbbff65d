#!/usr/bin/env bash
# Installs ParticleSSM's build and test dependencies from Debian packages.
# Idempotent: packages already present are left alone; apt-get update runs first.
set -euo pipefail
PKGS=(build-essential cmake ninja-build ccache pkg-config
      libinsighttoolkit5-dev libvtk9-dev libeigen3-dev libtinyxml2-dev nlohmann-json3-dev
      libgtest-dev googletest libbenchmark-dev libcli11-dev libomp-dev
      libcgal-dev libgmp-dev libmpfr-dev zlib1g-dev
      libopenmpi-dev openmpi-bin  # optional MPI ranks of pssm-permute (tested with mpirun -np 2)
      chromium)  # chromium: headless check of the HTML analysis report (Testing/AnalyzeReport)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
