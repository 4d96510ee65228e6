#!/usr/bin/env bash
# Runs on the GPU machine (the device tool, `carry: [".device/debs"]` after fetch_debs.sh): the
# BODex baseline on CUDA. Builds the GPU configuration, runs the BODex tests (the QP kernels
# against the CPU loop, BodexQpCuda.*, skipped elsewhere), times one batched QP evaluation on the
# GPU against the CPU (dexwrench_bench_bodex_qp, all cores and one), and runs the BODex box
# pipeline end to end on CUDA and on the CPU without the evaluator. Logs go to $OUT; every step
# gets what is left of BUDGET seconds (default 570).
#
#   bash tools/device/gpu_bodex.sh
set -uo pipefail
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out"
budget=${BUDGET:-570}
left() { local l=$((budget - SECONDS - 15)); [ "$l" -lt "$1" ] && echo $((l > 5 ? l : 5)) || echo "$1"; }

source "$(dirname "${BASH_SOURCE[0]}")/debs_prefix.sh"

{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; nproc; g++ --version | head -1; } \
  > "$out/build.log" 2>&1
cat "$out/build.log"

cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF -DDEXWRENCH_VIEWER_BUNDLE=OFF \
      -DCMAKE_CUDA_ARCHITECTURES=90 >> "$out/build.log" 2>&1 || { tail -30 "$out/build.log"; exit 1; }
grep "dexwrench:" "$out/build.log"
cmake --build build-gpu -j "$(nproc)" --target dexwrench dexwrench_tests dexwrench_bench_bodex_qp >> "$out/build.log" 2>&1 ||
  { grep -E "error" "$out/build.log" | head -40; exit 1; }
echo "build ok at ${SECONDS}s"

timeout "$(left 150)" build-gpu/tests/dexwrench_tests --gtest_filter='BodexQp*:BodexOptimizer*:Conformance*' \
  --gtest_brief=1 > "$out/tests_bodex.log" 2>&1
echo "bodex tests exit $? at ${SECONDS}s"; grep -E "PASSED|FAILED|SKIPPED|Failure" "$out/tests_bodex.log" | head -30

# The batched QP: GPU against all CPU cores, then against one core.
timeout "$(left 120)" build-gpu/dexwrench_bench_bodex_qp --batch 100,1000,10000 --repeats 5 \
  --json "$out/bench_bodex_qp.json" 2>&1 | tee "$out/bench_bodex_qp.md"
OMP_NUM_THREADS=1 timeout "$(left 120)" build-gpu/dexwrench_bench_bodex_qp --batch 100,1000 --repeats 3 \
  --json "$out/bench_bodex_qp_1thread.json" 2>&1 | tee "$out/bench_bodex_qp_1thread.md"

# The BODex box pipeline (Shadow, 100 poses, 500 iterations) on CUDA, then on the CPU, no evaluator.
for backend in cuda cpu; do
  timeout "$(left 150)" build-gpu/dexwrench run tasks/baselines/bodex.json -q --set backend=$backend \
    --set evaluator=null --set output=/tmp/bodex_$backend > "$out/bodex_run_$backend.log" 2>&1
  echo "bodex pipeline ($backend) exit $? at ${SECONDS}s"
  python3 -c "import json,sys; s=json.load(open('/tmp/bodex_$backend/summary.json')); print('$backend', json.dumps(s.get('timing', {}))[:400]); print(json.dumps(s.get('metrics', {}))[:400])" \
    2>&1 | tee -a "$out/bodex_runs.md"
done
exit 0
