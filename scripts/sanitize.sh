#!/usr/bin/env bash
# Sanitizer builds and runs (docs/reliability.md), each in its own build folder, reusing build.sh:
#   scripts/sanitize.sh asan [CTEST_ARGS...]   the whole tree with AddressSanitizer + UBSan
#                                              (-fno-sanitize-recover=all) in build-asan/, then the
#                                              complete CTest suite (or the CTEST_ARGS selection)
#   scripts/sanitize.sh asan-subset [...]     the same build limited to the program, its plugins and
#                                              the core, loader, host and fuzz-replay tests, then those
#                                              tests and e2e.bad_inputs (the part CI can afford)
#   scripts/sanitize.sh tsan [CTEST_ARGS...]   the program, its plugins, the e2e helpers and the core,
#                                              host and report tests with ThreadSanitizer in
#                                              build-tsan/, then every test of code that shares
#                                              memory between threads: the core's caches, the run
#                                              log, the report's readers and the study runner
# Reports abort the test that caused them; the suppression files in scripts/sanitizers/ hold only
# third-party reports, each with its reason. Exit status: ctest's.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
mode=${1:?usage: scripts/sanitize.sh asan|asan-subset|tsan [CTEST_ARGS...]}
shift
supp=$root/scripts/sanitizers
common="-O1 -g1 -fno-omit-frame-pointer"
case "$mode" in
  asan | asan-subset)
    build=${INKLEARN_ASAN_BUILD_DIR:-$root/build-asan}
    # No NDEBUG: Eigen's index assertions and libstdc++'s checked accessors find what ASan cannot
    # see inside one allocation.
    flags="$common -D_GLIBCXX_ASSERTIONS -fsanitize=address,undefined -fno-sanitize-recover=all"
    link="-fsanitize=address,undefined"
    targets=()
    default_tests=()
    if [ "$mode" = asan-subset ]; then
      for t in inklearn_app loader_tests core_tests host_tests inklearn_png_check inklearn_lasa_fixtures \
        replay_config replay_hanzi replay_csv replay_lasa replay_image replay_manifest; do
        targets+=(--target "$t")
      done
      default_tests=(-R "^(core_tests|loader_tests|host_tests|fuzz|loader)\\.|^e2e\\.bad_inputs\$")
    else
      # Not the pytest tests: CPython is not built with ASan, so the runtime would have to be
      # preloaded into the interpreter, whose own allocations LeakSanitizer then reports.
      default_tests=(-LE python)
    fi
    export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:halt_on_error=1"
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
    ;;
  tsan)
    build=${INKLEARN_TSAN_BUILD_DIR:-$root/build-tsan}
    flags="$common -fsanitize=thread"
    link="-fsanitize=thread"
    targets=(--target inklearn_app --target inklearn_lasa_fixtures --target inklearn_png_check --target host_tests
      --target core_tests --target report_tests --target fixture_crashing_mixture)
    default_tests=(-R "^e2e\\.(bench_|report_)|^(core|host|report)_tests\\.")
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
    ;;
  *)
    echo "sanitize.sh: unknown mode '$mode' (asan, asan-subset or tsan)" >&2
    exit 2
    ;;
esac
# Instrumented code runs several times slower: every end-to-end time limit is multiplied by 4
# (INKLEARN_TEST_TIME_SCALE, cmake/InklearnTest.cmake; the drivers read it from the environment).
export INKLEARN_TEST_TIME_SCALE=4
start=$(date +%s)
# Warnings are not errors here: GCC warns differently at -O1 with instrumentation (false
# maybe-uninitialized in libstdc++ regex); the ordinary build keeps -Werror.
INKLEARN_BUILD_DIR=$build bash "$root/scripts/build.sh" "${targets[@]}" \
  -DCMAKE_CXX_FLAGS_RELEASE="$flags" -DCMAKE_EXE_LINKER_FLAGS="$link" \
  -DCMAKE_SHARED_LINKER_FLAGS="$link" -DCMAKE_MODULE_LINKER_FLAGS="$link" -DINKLEARN_WERROR=OFF \
  -DINKLEARN_TEST_TIME_SCALE=$INKLEARN_TEST_TIME_SCALE
built=$(date +%s)
[ $# -gt 0 ] || set -- "${default_tests[@]}"
set +e
ctest --test-dir "$build" -j2 --output-on-failure --timeout 900 "$@"
rc=$?
set -e
echo "sanitize.sh $mode: build $((built - start)) s, tests $(($(date +%s) - built)) s, ctest exit $rc"
exit $rc
