#!/usr/bin/env bash
# Runs on the GPU machine (the device tool, `carry: [".device/debs"]` after fetch_debs.sh):
# builds the GPU configuration, runs the CUDA tests, the synthesis benchmark CPU vs CUDA, the
# pose-by-pose parity runs, compute-sanitizer (memcheck, racecheck) over the CUDA tests and Table IV on CUDA. Logs go
# to $OUT. Every step after the build gets what is left of a budget of BUDGET seconds
# (default 570, inside the device tool's 10-minute limit), so one call brings back what
# fitted.
#
#   bash tools/device/gpu_synthesis.sh [all|tests|rest|check]
# tests: build, CUDA tests, benchmark; rest: sanitizer, Table IV (build-gpu is kept between
# two calls on one warm machine); check: CUDA tests, the pose-by-pose parity runs
# (synthesis_parity.py) and sanitizer only. TEST_FILTER and
# SANITIZE_FILTER (gtest filters) narrow the tests and the sanitized tests, e.g. to re-check one
# test in a short call; PARITY=0 leaves out the parity runs.
set -uo pipefail
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out"
root=$(pwd)
budget=${BUDGET:-570}
# Seconds for the next step: at most $1, and what the budget leaves (less a margin).
left() { local l=$((budget - SECONDS - 15)); [ "$l" -lt "$1" ] && echo $((l > 5 ? l : 5)) || echo "$1"; }

# Debian packages (hand loading: urdfdom) into a prefix.
source "$(dirname "${BASH_SOURCE[0]}")/debs_prefix.sh"

{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; nproc; g++ --version | head -1; } \
  > "$out/build.log" 2>&1
cat "$out/build.log"  # the machine first (at most 8 files come back: the build log holds it)

cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF -DDEXWRENCH_VIEWER_BUNDLE=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 >> "$out/build.log" 2>&1 || { tail -30 "$out/build.log"; exit 1; }
grep "dexwrench:" "$out/build.log"
cmake --build build-gpu -j "$(nproc)" --target dexwrench dexwrench_tests >> "$out/build.log" 2>&1 ||
  { grep -E "error" "$out/build.log" | head -40; exit 1; }
echo "build ok at ${SECONDS}s"

phase=${1:-all}
tests=build-gpu/tests/dexwrench_tests
if [ "$phase" != rest ]; then
  filter=${TEST_FILTER:-'*Cuda*:*Bvh*:Kinematics*:CudaKinematics*:EnergyCuda*:SynthesisCli.*'}
  timeout "$(left 100)" $tests --gtest_filter="$filter" --gtest_brief=1 > "$out/tests_cuda.log" 2>&1
  echo "cuda tests exit $? at ${SECONDS}s"; grep -E "PASSED|FAILED|SKIPPED|Failure|error" "$out/tests_cuda.log" | head -40

  if [ "$phase" != check ]; then
    DEXWRENCH_CLI=$root/build-gpu/dexwrench PYTHONUNBUFFERED=1 timeout "$(left 200)" python3 tools/bench/synthesis_cuda.py \
      --out /tmp/bench_cuda --json "$out/bench_cuda.json" 2>&1 | tee "$out/bench_cuda.md"
    echo "bench done at ${SECONDS}s"
  fi
  [ "$phase" = tests ] && exit 0
  if [ "${PARITY:-1}" = 1 ]; then
    DEXWRENCH_CLI=$root/build-gpu/dexwrench PYTHONUNBUFFERED=1 timeout "$(left 240)" python3 tools/bench/synthesis_parity.py \
      --out /tmp/parity --json "$out/parity.json" 2>&1 | tee "$out/parity.md"
    echo "parity done at ${SECONDS}s"
  fi
fi

# compute-sanitizer over the CUDA tests (memcheck first: it is the quicker).
sanitizer=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null)
sanitize() {
  local tool=$1
  [ -n "$sanitizer" ] || { echo "compute-sanitizer not found"; return; }
  timeout "$(left 120)" $sanitizer --tool "$tool" --error-exitcode 3 $tests --gtest_filter="${SANITIZE_FILTER:-*Cuda*}" --gtest_brief=1 \
    > "$out/sanitizer_$tool.log" 2>&1
  echo "compute-sanitizer $tool exit $? at ${SECONDS}s"; grep -E "SUMMARY|PASSED|FAILED" "$out/sanitizer_$tool.log" | head -5
}
sanitize memcheck

# Table IV's time and memory columns on the GPU (no MuJoCo there: SS stays empty).
if [ "$phase" != check ]; then
  timeout "$(left 150)" build-gpu/dexwrench run tasks/paper/table4.json -q --set output=/tmp/table4_cuda \
    --set 'set=["backend=cuda","evaluator=null","gws.metric_samples=2000"]' > "$out/table4_cuda.log" 2>&1
  echo "table4 exit $? at ${SECONDS}s"; cp /tmp/table4_cuda/table4.md "$out/" 2>/dev/null
  tail -15 "$out/table4_cuda.log"
fi

sanitize racecheck
exit 0
