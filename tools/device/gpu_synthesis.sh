#!/usr/bin/env bash
# Runs on the GPU machine (the device tool, `carry: [".device"]` after fetch_debs.sh):
# builds the GPU configuration, runs the CUDA tests (plain, then under compute-sanitizer
# memcheck and racecheck), and the synthesis benchmark CPU vs CUDA. Logs go to $OUT.
#
#   bash tools/device/gpu_synthesis.sh [all|tests|rest]
# tests: build, CUDA tests, benchmark; rest: Table IV on CUDA, compute-sanitizer.
# (two calls on one warm machine fit the 10-minute limit: `tests` then `rest`; the build
# folder build-gpu is kept between them)
set -uo pipefail
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out"
root=$(pwd)

# Debian packages into a prefix; their CMake files name /usr, so point them at it.
prefix=/tmp/dw-prefix
mkdir -p $prefix
for f in .device/debs/*.deb; do dpkg -x "$f" $prefix; done
grep -rl '/usr/' $prefix/usr/lib/x86_64-linux-gnu/*/cmake $prefix/usr/share/*/cmake 2>/dev/null |
  xargs -r sed -i "s#\"/usr/#\"$prefix/usr/#g; s#;/usr/#;$prefix/usr/#g"
export CMAKE_PREFIX_PATH=$prefix/usr
export LD_LIBRARY_PATH=$prefix/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}

{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; nproc; g++ --version | head -1; } \
  > "$out/machine.txt" 2>&1
cat "$out/machine.txt"

cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF -DDEXWRENCH_VIEWER_BUNDLE=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 > "$out/configure.log" 2>&1 || { tail -30 "$out/configure.log"; exit 1; }
grep "dexwrench:" "$out/configure.log"
cmake --build build-gpu -j "$(nproc)" --target dexwrench dexwrench_tests > "$out/build.log" 2>&1 || { grep -E "error" "$out/build.log" | head -40; exit 1; }
echo "build ok"

phase=${1:-all}
tests=build-gpu/tests/dexwrench_tests
if [ "$phase" != rest ]; then
filter='*Cuda*:*Bvh*:Kinematics*:CudaKinematics*:EnergyCuda*:SynthesisCli.*'
$tests --gtest_filter="$filter" --gtest_brief=1 > "$out/tests_cuda.log" 2>&1
echo "cuda tests exit $?"; grep -E "PASSED|FAILED|SKIPPED|Failure|error" "$out/tests_cuda.log" | head -40

DEXWRENCH_CLI=$root/build-gpu/dexwrench PYTHONUNBUFFERED=1 timeout 300 python3 tools/bench/synthesis_cuda.py \
  --out /tmp/bench_cuda --json "$out/bench_cuda.json" 2>&1 | tee "$out/bench_cuda.md"
fi

sanitize() {
sanitizer=$(command -v compute-sanitizer || ls /usr/local/cuda/bin/compute-sanitizer 2>/dev/null)
if [ -n "$sanitizer" ]; then
  for tool in memcheck racecheck; do
    timeout 140 $sanitizer --tool $tool --error-exitcode 3 $tests --gtest_filter='*Cuda*' --gtest_brief=1 \
      > "$out/sanitizer_$tool.log" 2>&1
    echo "compute-sanitizer $tool exit $?"; grep -E "ERROR SUMMARY|PASSED|FAILED" "$out/sanitizer_$tool.log" | head -5
  done
else
  echo "compute-sanitizer not found"
fi
}
[ "$phase" = tests ] && exit 0

# Table IV's time and memory columns on the GPU (no MuJoCo there: SS stays empty).
timeout 240 build-gpu/dexwrench run tasks/paper/table4.json -q --set output=/tmp/table4_cuda \
  --set 'set=["backend=cuda","evaluator=null","gws.metric_samples=2000"]' > "$out/table4_cuda.log" 2>&1
echo "table4 exit $?"; cp /tmp/table4_cuda/table4.md /tmp/table4_cuda/table4.json "$out/" 2>/dev/null
tail -15 "$out/table4_cuda.log"

# Last, as it is the slowest: compute-sanitizer over the CUDA tests.
sanitize
exit 0
