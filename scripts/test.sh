#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs the Debian packages and the
# hanzi-writer-data package (tests that need it skip with a message when npm cannot fetch it),
# builds (the same build as scripts/demo.sh, warnings as errors) and runs every CTest test (unit,
# conformance, end-to-end) on both cores.
#   scripts/test.sh --sanitize   instead: the suite under ASan + UBSan, the study tests under TSan
#                                (scripts/sanitize.sh, docs/reliability.md)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup-deps.sh"
bash "$root/scripts/setup-hanzi.sh" || echo "test.sh: hanzi-writer-data not installed; the tests over it will skip"
if [ "${1:-}" = "--sanitize" ]; then
  bash "$root/scripts/sanitize.sh" asan
  exec bash "$root/scripts/sanitize.sh" tsan
fi
bash "$root/scripts/build.sh"
ctest --test-dir "${INKLEARN_BUILD_DIR:-$root/build}" -j2 --output-on-failure --timeout 600
