#!/usr/bin/env bash
# Installs the Debian 12 packages inklearn builds and tests with. Idempotent; needs root (or sudo).
set -euo pipefail
PKGS=(cmake g++ make ninja-build ccache pkg-config
      libeigen3-dev libopencv-dev libopencv-contrib-dev libceres-dev
      libboost-dev libboost-filesystem-dev catch2 nlohmann-json3-dev libvalijson-dev
      libcli11-dev libspdlog-dev libtbb-dev libmatio-dev zlib1g-dev libbenchmark-dev
      libarmadillo-dev python3-sklearn python3-numpy
      fonts-lxgw-wenkai fonts-noto-cjk                        # test images in fonts independent of the prior
      libmujoco-dev                                           # the mujoco-arm executor plugin
      pybind11-dev python3-dev python3-pytest python3-matplotlib  # the Python module and its tests
      chromium                                                # the study report, checked in a browser
      slurmctld slurmd slurm-client munge                     # studies on a Slurm cluster (tests start a private one)
      clang-14 libfuzzer-14-dev)                              # fuzzing and the sanitizer builds
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm fetches hanzi-writer-data (scripts/setup-hanzi.sh); any npm on PATH will do.
command -v npm >/dev/null || missing+=(npm)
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
