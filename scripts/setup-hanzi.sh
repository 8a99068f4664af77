#!/usr/bin/env bash
# Installs the character data of hanzi-writer-data@2.0.1 (9574 characters, Arphic Public License)
# into a project-local folder, for rendering and benchmarking the full set.
#
#   scripts/setup-hanzi.sh [DEST]     DEST defaults to $HOME/.cache/inklearn/hanzi-writer-data
#
# Uses `npm pack` (the npm registry only), checks the tarball's sha256, unpacks the package into
# DEST (one <char>.json per character, e.g. 水.json, plus ARPHICPL.TXT) and verifies the count.
# Idempotent: a DEST that already holds the verified set is left as it is.
set -euo pipefail

readonly PKG="hanzi-writer-data@2.0.1"
readonly TARBALL="hanzi-writer-data-2.0.1.tgz"
readonly SHA256="72baf3d82b114e60d6e40ea05f24d2262a05cd39d544e2f322ba2fceb7beff15"
readonly EXPECTED=9574
DEST="${1:-${HOME}/.cache/inklearn/hanzi-writer-data}"

# Character files: every *.json but the package's own package.json.
count_chars() {
  find "$1" -maxdepth 1 -type f -name '*.json' ! -name package.json | wc -l
}

if [ -f "${DEST}/.complete" ] && [ "$(count_chars "${DEST}")" -eq "${EXPECTED}" ]; then
  echo "setup-hanzi: ${EXPECTED} characters already in ${DEST}"
  exit 0
fi

command -v npm >/dev/null || { echo "setup-hanzi: npm not found (Debian: apt-get install npm)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
(cd "${work}" && npm pack --silent "${PKG}" >/dev/null)
actual="$(sha256sum "${work}/${TARBALL}" | cut -d' ' -f1)"
if [ "${actual}" != "${SHA256}" ]; then
  echo "setup-hanzi: ${TARBALL} has sha256 ${actual}, expected ${SHA256}" >&2
  exit 1
fi
tar -xzf "${work}/${TARBALL}" -C "${work}"

# Unpack into a sibling folder first, then swap, so DEST is never left half-written.
mkdir -p "$(dirname "${DEST}")"
staging="${DEST}.partial"
rm -rf "${staging}"
mv "${work}/package" "${staging}"
n="$(count_chars "${staging}")"
if [ "${n}" -ne "${EXPECTED}" ]; then
  echo "setup-hanzi: the package holds ${n} character files, expected ${EXPECTED}" >&2
  exit 1
fi
touch "${staging}/.complete"
rm -rf "${DEST}"
mv "${staging}" "${DEST}"
echo "setup-hanzi: installed ${EXPECTED} characters of ${PKG} into ${DEST}"
