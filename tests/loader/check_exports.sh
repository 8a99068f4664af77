#!/usr/bin/env bash
# Checks that each plugin in DIR exports exactly one defined dynamic symbol, the manifest.
# More exports (e.g. STB_GNU_UNIQUE symbols from header-only libraries) can make glibc refuse
# to unload the library and hide lifetime bugs (docs/architecture.md).
set -euo pipefail
dir=${1:?usage: check_exports.sh PLUGIN_DIR}
shopt -s nullglob
files=("$dir"/inklearn_plugin_*.so)
[ ${#files[@]} -gt 0 ] || { echo "no plugins in $dir"; exit 1; }
status=0
for f in "${files[@]}"; do
  syms=$(nm -D --defined-only "$f" | awk '{print $3}' | sort -u)
  if [ "$syms" != "inklearn_plugin_manifest_v1" ]; then
    echo "FAIL $f exports:"; echo "$syms" | sed 's/^/  /'; status=1
  else
    echo "ok   $f"
  fi
done
exit $status
