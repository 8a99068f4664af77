#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs the Debian packages, builds with
# warnings as errors, runs every CTest test (unit, conformance, end-to-end) on both cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup-deps.sh"
bash "$root/scripts/build.sh"
ctest --test-dir "${INKLEARN_BUILD_DIR:-$root/build}" -j2 --output-on-failure --timeout 600
