#!/usr/bin/env bash
# Runs on the GPU machine (the device tool, `carry: [".device/debs"]` after fetch_debs.sh): the
# BODex baseline on CUDA. Builds the GPU configuration, runs the BODex tests (the QP kernels
# against the CPU loop, BodexQpCuda.*, skipped elsewhere), times one batched QP evaluation on the
# GPU against the CPU (dexwrench_bench_bodex_qp, all cores and one), and runs Ours and the BODex
# box pipeline side by side on CUDA (and BODex on the CPU) without the evaluator, every run with
# the same object queries (geometry.bvh, penetration.bvh). Logs go to $OUT; every step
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

# Side by side on one GPU: Ours (box_grasp, Shadow) and BODex (tasks/baselines/bodex.json), 100 poses,
# 500 iterations each, on CUDA, then BODex on the CPU; no evaluator (no MuJoCo there: SS comes from
# the CPU runs of docs/baselines.md, the poses being the same function of the same starts).
run_one() {  # name pipeline backend extra-args...
  local name=$1 pipeline=$2 backend=$3; shift 3
  timeout "$(left 150)" build-gpu/dexwrench run "$pipeline" -q --set backend="$backend" --set evaluator=null \
    --set 'geometry={"type":"geometry.bvh","sdf_resolution":64,"sdf_padding":0.03}' \
    --set 'penetration={"type":"penetration.bvh"}' --set output=/tmp/run_$name "$@" > "$out/run_$name.log" 2>&1
  echo "$name exit $? at ${SECONDS}s"
  python3 -c "import json; s=json.load(open('/tmp/run_$name/summary.json')); t=s.get('timing', {}); o=s.get('optimizer', {}); print('| $name | %s | %.3f | %s | %s |' % ('$backend', t.get('synthesis_seconds', float('nan')), o.get('evaluations'), s.get('metrics', {}).get('epsilon_mean')))" \
    2>&1 | tee -a "$out/runs.md"
}
echo "| run | backend | synthesis (s) | pose evaluations | epsilon mean |" | tee "$out/runs.md"
echo "| --- | --- | --- | --- | --- |" | tee -a "$out/runs.md"
run_one ours_cuda tasks/box_grasp.json cuda --set hand.path=hands/shadow/shadow.json
run_one bodex_cuda tasks/baselines/bodex.json cuda
run_one bodex_cpu tasks/baselines/bodex.json cpu
exit 0
