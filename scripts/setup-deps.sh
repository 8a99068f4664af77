#!/usr/bin/env bash
# Installs the Debian 12 packages inklearn builds and tests with. Idempotent; needs root (or sudo).
set -euo pipefail
PKGS=(cmake g++ make ccache pkg-config
      libeigen3-dev libopencv-dev libopencv-contrib-dev libceres-dev
      libboost-dev libboost-filesystem-dev catch2 nlohmann-json3-dev libvalijson-dev
      libcli11-dev libspdlog-dev libtbb-dev libmatio-dev libbenchmark-dev
      libarmadillo-dev python3-sklearn python3-numpy)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#PKGS[@]} Debian packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
