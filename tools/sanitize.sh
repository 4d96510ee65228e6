#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (g++,
# CUDA off), run by ctest; any finding fails its test (halt_on_error, non-zero exit).
#
#   bash tools/sanitize.sh [CTEST_ARGS ...]     # e.g. -R Reliability
#   BUILD_DIR (default build-asan), JOBS (default: number of cores)
#   SANITIZE_SKIP_BUILD=1: run the tests of the last build
#
# On a shared machine: nice -n 19 bash tools/sanitize.sh
#
# Built to finish on a 2-core machine: its own folder, -O1 -g1 (line tables are all a
# report needs), CUDA off, only the targets the tests run (no benchmarks), ccache.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build-asan}
jobs=${JOBS:-$(nproc)}
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
flags="$san -fno-omit-frame-pointer"
# ccache shares objects between checkouts when paths below the base are relative.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(dirname "$root")}

mkdir -p "$build_dir"
if [ "${SANITIZE_SKIP_BUILD:-0}" != 1 ]; then
  # RelWithDebInfo's own -O2 -g would come after CMAKE_CXX_FLAGS and win: set it to -O1 -g1.
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEXWRENCH_CUDA=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" -DCMAKE_MODULE_LINKER_FLAGS="$san" \
    > "$build_dir/configure.log" 2>&1 || { cat "$build_dir/configure.log"; exit 1; }
  # What ctest runs: the test executable (it depends on the CLI and every plugin), the corpus
  # replays and the Python module; not the benchmarks.
  targets=(dexwrench_tests)
  for t in $(cmake --build "$build_dir" --target help | sed -n 's/^\.\.\. \(fuzz_replay_[a-z_]*\|dexwrench_python\).*/\1/p'); do
    targets+=("$t")
  done
  cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}"
fi

# Every process the tests start (the CLI too) inherits these.
# The tests that build plugins outside the tree (external_plugin_test, scaffold_test) run
# CMake: CXXFLAGS/LDFLAGS make those builds sanitized too, since an uninstrumented program
# cannot load the instrumented libdexwrench.so (ASan's runtime must come first).
export CXXFLAGS="$flags" LDFLAGS="$san"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:exitcode=86:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=87"
# use_tls=0: GCC 12's LeakSanitizer crashes ("Tracer caught signal 11") reading the dynamic
# TLS of a worker thread (a runtime bug, fixed upstream) at the exit of every synthesis run.
# Without TLS as a root a leak check can only report more, never less; the two glibc
# buffers that only TLS points to are in tools/lsan.supp.
export LSAN_OPTIONS="suppressions=$root/tools/lsan.supp:print_suppressions=0:use_tls=0"
cd "$root"
status=0
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" --timeout 1500 -E '^python_tests$' "$@" || status=$?

# The Python tests: the interpreter is not instrumented, so the runtime is preloaded into it.
# Leak checking is off for them (CPython keeps its objects until exit by design); the CLI
# processes they start inherit this.
# (the listing is read whole first: grep -q would stop ctest with SIGPIPE under pipefail)
listing=$(ctest --test-dir "$build_dir" -N -R '^python_tests$' "$@")
if grep -q 'python_tests' <<< "$listing"; then
  LD_PRELOAD="$(g++ -print-file-name=libasan.so) $(g++ -print-file-name=libubsan.so)" \
  ASAN_OPTIONS="detect_leaks=0:halt_on_error=1:exitcode=86" \
    ctest --test-dir "$build_dir" --output-on-failure --timeout 1500 -R '^python_tests$' || status=$?
fi
exit $status
