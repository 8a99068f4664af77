#!/usr/bin/env bash
# Long fuzzing runs (docs/reliability.md): builds the libFuzzer targets of tests/fuzz with clang-14,
# AddressSanitizer and UndefinedBehaviorSanitizer into build-fuzz/ and runs one of them.
#   bench/fuzz/run.sh TARGET SECONDS [LIBFUZZER_ARGS...]    TARGET: config hanzi csv lasa image manifest
# The live corpus grows in build-fuzz/corpus/TARGET (seeded from tests/fuzz/corpus/TARGET); crashes
# land in build-fuzz/crashes/TARGET. The last line printed is a JSON summary (executions, cov, ft).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
target=${1:?usage: bench/fuzz/run.sh TARGET SECONDS [LIBFUZZER_ARGS...]}
seconds=${2:?usage: bench/fuzz/run.sh TARGET SECONDS [LIBFUZZER_ARGS...]}
shift 2
build=${INKLEARN_FUZZ_BUILD_DIR:-$root/build-fuzz}
flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all"
export CCACHE_BASEDIR=$root CCACHE_NOHASHDIR=true
mkdir -p "$build"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS_RELEASE="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" -DINKLEARN_FUZZ=ON -DINKLEARN_BUILD_BENCH=OFF \
    >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
fi
cmake --build "$build" -j"$(nproc)" --target "fuzz_$target"
corpus=$build/corpus/$target
crashes=$build/crashes/$target
mkdir -p "$corpus" "$crashes"
log=$build/fuzz-$target.log
set +e
"$build/bin/fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 \
  -artifact_prefix="$crashes/" "$@" "$corpus" "$root/tests/fuzz/corpus/$target" 2>&1 | tee "$log" | grep -v "^#[0-9]*.*\(NEW\|REDUCE\|pulse\)"
rc=${PIPESTATUS[0]}
set -e
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
last=$(grep -E "^#[0-9]+" "$log" | tail -1)
cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
printf '{"bench":"fuzz","target":"%s","seconds":%s,"executions":%s,"cov":%s,"ft":%s,"corpus":%s,"crashes":%s,"exit":%s}\n' \
  "$target" "$seconds" "${execs:-0}" "${cov:-0}" "${ft:-0}" "$(ls "$corpus" | wc -l)" "$(ls "$crashes" | wc -l)" "$rc"
exit "$rc"
