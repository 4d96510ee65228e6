#!/usr/bin/env bash
# Runs on the GPU machine (the `device` tool): builds the GPU configuration from a
# snapshot of the committed tree, runs the test suite (CUDA parity included) and
# the GWS benchmark, and leaves logs in $OUT.
#
# Here:  git archive --format=tar HEAD > .device/src.tar
# There: bash tools/device/gpu_checks.sh .device/src.tar
set -uo pipefail
snapshot=${1:-.device/src.tar}
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out" /tmp/dw-src
tar -xf "$snapshot" -C /tmp/dw-src
cd /tmp/dw-src

{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; nproc; g++ --version | head -1; } \
  > "$out/machine.txt" 2>&1
cat "$out/machine.txt"

# CPU-only plugins (Qhull, NLopt, Ceres, FCL, Embree, MuJoCo) are off: that machine lacks them.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 > "$out/configure.log" 2>&1 || { tail -30 "$out/configure.log"; exit 1; }
grep "dexwrench:" "$out/configure.log"
cmake --build build -j "$(nproc)" > "$out/build.log" 2>&1 || { grep -E "error" "$out/build.log" | head -30; exit 1; }
echo "build ok"

build/tests/dexwrench_tests --gtest_brief=1 > "$out/tests.log" 2>&1
echo "tests exit $?"; grep -E "Cuda|PASSED|FAILED|SKIPPED" "$out/tests.log" | head -20
build/tests/dexwrench_tests --gtest_filter='*Cuda*' 2>&1 | grep -E "OK|FAILED|SKIPPED" | head

# The benchmark: all cores, then 2 threads for comparison with the 2-core CI machine.
build/dexwrench_bench_gws --m 5,7 --K 1000,10000,100000,1000000 --repeats 30 \
  --baseline-cases 0 --json "$out/bench_gpu.json" | tee "$out/bench_gpu.txt"
OMP_NUM_THREADS=2 build/dexwrench_bench_gws --m 5,7 --K 1000000 --repeats 10 \
  --baseline-cases 0 | tee "$out/bench_gpu_2threads.txt"
