#!/usr/bin/env bash
# Runs on the GPU machine (the device tool; first, here: `bash tools/device/fetch_debs.sh` and
# `bash tools/device/fetch_debs.sh dataset`, then `carry: [".device"]`): builds the CUDA
# configuration with MuJoCo, Qhull and OpenMPI from the carried Debian packages (that machine
# has no MuJoCo and no package registry), then
#   (a) the throughput benchmark: synthesis alone at 100k poses (one GPU launch of 5,000 objects x
#       20 poses, no evaluator), and the evaluation rate on all cores (the commit stage: metrics,
#       MuJoCo's community protocol, writing);
#   (b) Table V full (tasks/paper/table5.json, 100k grasps): it resumes, so a second call on a
#       warm machine goes on where the first stopped (results/table5_gpu is kept between calls);
#   (c) mpirun -np 2 on the one GPU, compared object by object with one process.
# Every step gets what is left of BUDGET seconds (default 570, inside the tool's 10 minutes);
# results go to $OUT (8 files: report.md, build.log, bench.log, bench_synthesis.json, bench_eval.json,
# mpi.log, table5.log, table5_summary.json).
#
#   bash tools/device/gpu_dataset.sh [all | PHASE...] (PHASE: probe rows bench mpi table5; none: the build alone)   (all: a, c, then b with what is left;
#   probe: the stage timings of one object's PROBE_POSES poses, default 100000, PROBE_SET more --set arguments, PROFILE=1 under nsys; with TEST_FILTER and
#   CMAKE_EXTRA=-DBUILD_TESTING=ON the CUDA tests of that filter run first)
# Environment: BUDGET, ROWS and ROWS_SIZE (the rows phase: which rows, which preset), SYNTH_OBJECTS (5000: objects of the 100k-pose launch), EVAL_OBJECTS (48),
# TABLE5_SET (extra --set arguments for Table V, e.g. "objects_per_batch=500"), TABLE5_SHARD (I/N: one shard of it). For a try on a
# machine without a GPU: BACKEND=cpu CMAKE_EXTRA=-DDEXWRENCH_CUDA=OFF (SYSTEM_MPI=1: the
# machine's own mpirun rather than the carried OpenMPI), BUILD_DIR (SKIP_BUILD=1: use it as it is), and
# small sizes (SYNTH_OBJECTS=4 EVAL_OBJECTS=2 TABLE5_SET="object.count=4 batch=2 optimizer.iterations=20").
set -uo pipefail
out=${OUT:-/tmp/dexwrench-out}
mkdir -p "$out"
root=$(pwd)
budget=${BUDGET:-570}
phases=" ${*:-all} "
# Whether a phase was asked for ("all": bench, mpi and table5).
wants() { [[ "$phases" == *" $1 "* ]] || { [[ "$phases" == *" all "* ]] && [ "$1" != probe ]; }; }
left() { local l=$((budget - SECONDS - 15)); [ "$l" -lt "$1" ] && echo $((l > 5 ? l : 5)) || echo "$1"; }
report=$out/report.md
say() { echo "$*" | tee -a "$report"; }
: > "$report"

# ---- packages: urdfdom (debs_prefix.sh), then MuJoCo, Qhull and OpenMPI into the same prefix ----
source "$(dirname "${BASH_SOURCE[0]}")/debs_prefix.sh"
if ls .device/debs-dataset/*.deb > /dev/null 2>&1; then
  for f in .device/debs-dataset/*.deb; do dpkg -x "$f" $prefix; done
else
  say "no .device/debs-dataset (run tools/device/fetch_debs.sh dataset here first): no MuJoCo, no MPI"
fi
ompi=$prefix/usr/lib/x86_64-linux-gnu/openmpi
export LD_LIBRARY_PATH=$prefix/usr/lib/x86_64-linux-gnu:$LD_LIBRARY_PATH
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_plm=isolated OMPI_MCA_btl=self,vader \
  OMPI_MCA_btl_vader_single_copy_mechanism=none
mpi_args=()
# The carried OpenMPI by default: the machine's own mpirun (an Ubuntu 24.04 image's, 2026-12-22)
# failed against the carried Debian libraries on LD_LIBRARY_PATH ("undefined symbol:
# PMIx_Info_create"). SYSTEM_MPI=1 uses the machine's where nothing is carried.
mpirun=""
[ "${SYSTEM_MPI:-0}" = 1 ] || [ ! -x $prefix/usr/bin/orterun ] && mpirun=$(command -v mpirun || true)
if [ -z "$mpirun" ] && [ -x $prefix/usr/bin/orterun ]; then
  # The carried OpenMPI, unpacked away from /usr: its own relocation variables (checked on
  # Debian 12: ompi_info --path all then names the prefix, and orterun -np 2 runs).
  export LD_LIBRARY_PATH=$ompi/lib:$LD_LIBRARY_PATH
  export OPAL_PREFIX=$prefix/usr OPAL_LIBDIR=$ompi/lib OPAL_INCLUDEDIR=$ompi/include
  export OPAL_DATADIR=$prefix/usr/share/openmpi OPAL_PKGDATADIR=$prefix/usr/share/openmpi
  export PMIX_INSTALL_PREFIX=$prefix/usr/lib/x86_64-linux-gnu/pmix2
  export HWLOC_PLUGINS_PATH=$prefix/usr/lib/x86_64-linux-gnu/hwloc
  mpirun=$prefix/usr/bin/orterun
  mpi_args=(-DMPI_CXX_COMPILER=$prefix/usr/bin/mpicxx.openmpi -DMPI_C_COMPILER=$prefix/usr/bin/mpicc.openmpi
            -DMPIEXEC_EXECUTABLE="$mpirun")
fi

{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv; echo "cores: $(nproc)"; g++ --version | head -1;
  echo "mpirun: ${mpirun:-none}"; } > "$out/build.log" 2>&1
cat "$out/build.log" >> "$report"

build=${BUILD_DIR:-build-gpu-dataset}
backend=${BACKEND:-cuda}
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  # shellcheck disable=SC2086
  cmake -S . -B $build -DCMAKE_BUILD_TYPE=Release -DDEXWRENCH_CPU_PLUGINS=OFF -DDEXWRENCH_PHYSICS=ON \
        -DDEXWRENCH_VIEWER_BUNDLE=OFF -DBUILD_TESTING=OFF -DCMAKE_CUDA_ARCHITECTURES=90 "${mpi_args[@]}" ${CMAKE_EXTRA:-} \
        >> "$out/build.log" 2>&1 || { tail -30 "$out/build.log"; exit 1; }
  grep "dexwrench:" "$out/build.log" | tee -a "$report"
  cmake --build $build -j "$(nproc)" >> "$out/build.log" 2>&1 || { grep -E "error" "$out/build.log" | head -40; exit 1; }
fi
say "build ok at ${SECONDS}s"
cli=$root/$build/dexwrench
export DEXWRENCH_CLI=$cli
"$cli" plugins 2>&1 | grep -E "^(job.dataset|evaluator.mujoco|decomposition.planes)" | tee -a "$report"

# One line of a summary's figures.
figures() {
  ${PYTHON:-python3} - "$1" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1])); r = s["this_run"]
p = r["processes"][0]
print("objects %d/%d, grasps %d; SS %s %%, MP %.2f mm, eps %.3f, valid %d; this run: %d grasps in %.1f s = %.1f grasps/s; "
      "optimization alone %.0f poses/s (%.1f s); synthesis incl. query structures %.0f poses/s; commit stage %.1f grasps/s "
      "(simulation %.2f s a grasp on one thread, %.2f s of CPU; %d threads); host peak %.0f MB, GPU peak %.0f MB; device %s" % (
      s["objects"], s["objects_in_set"], s["grasps"], s["ss_percent"], s["mp_mm"], s["epsilon_mean"], s["valid_grasps"],
      r["grasps"], r["wall_seconds"], r["grasps_per_second"], r["optimize_poses_per_second"], p["optimize_seconds"],
      r["synthesis_poses_per_second"], r["commit_grasps_per_second"], r["simulate_seconds_per_grasp_per_thread"],
      r["simulate_cpu_seconds_per_grasp"], p["threads"], r["host_peak_mb"], r["gpu_peak_mb"], p["device"]))
EOF
}

if wants probe; then
  # (p) where a GPU iteration's time goes at scale: one object, PROBE_POSES Shadow poses (Table V's
  # settings, no restarts, no evaluator); job.synthesis writes the stage timings into its summary.
  # PROFILE=1: under Nsight Systems where the machine has it (nsys), the kernels' total times
  # (probe_N_kernels.csv): which kernel of which stage to work on.
  nsys=""
  if [ "${PROFILE:-0}" = 1 ]; then
    nsys=$(command -v nsys || ls /usr/local/cuda/bin/nsys /opt/nvidia/nsight-systems/*/bin/nsys 2>/dev/null | head -1)
    say "(p) profiler: ${nsys:-none found (no nsys on PATH, in /usr/local/cuda/bin or /opt/nvidia)}"
  fi
  # PROBE_SET: more --set arguments, e.g. "energies[0].fused=false" (the task energy's three kernels).
  psets=(); for s in ${PROBE_SET:-}; do psets+=(--set "$s"); done
  for n in ${PROBE_POSES:-100000}; do
    rm -rf /tmp/dw_probe /tmp/dw_probe_$n.nsys-rep
    wrap=(); [ -n "$nsys" ] && wrap=("$nsys" profile --trace=cuda --sample=none --cpuctxsw=none -o /tmp/dw_probe_$n)
    timeout "$(left 150)" "${wrap[@]}" "$cli" run tasks/box_grasp.json -q --set output=/tmp/dw_probe --set backend=$backend \
      --set hand.path=hands/shadow/shadow.json --set batch="$n" --set restarts=0 --set evaluator=null \
      --set gws.metric_samples=2000 "${psets[@]}" > "$out/probe_$n.log" 2>&1
    say "(p) one object, $n Shadow poses: exit $? at ${SECONDS}s; $(grep -E 'poses of' "$out/probe_$n.log" | head -1)"
    if [ -n "$nsys" ] && [ -f /tmp/dw_probe_$n.nsys-rep ]; then
      timeout "$(left 60)" "$nsys" stats --report cuda_gpu_kern_sum --format csv -o "$out/probe_${n}" /tmp/dw_probe_$n.nsys-rep \
        > /dev/null 2>&1
      kernels=$(ls "$out"/probe_${n}*kern_sum*.csv 2>/dev/null | head -1)
      [ -n "$kernels" ] && mv "$kernels" "$out/probe_${n}_kernels.csv" && head -12 "$out/probe_${n}_kernels.csv" | cut -c1-200 | tee -a "$report"
    fi
    ${PYTHON:-python3} -c "import json,sys; t=json.load(open('/tmp/dw_probe/summary.json'))['timing']; json.dump(t, open(sys.argv[1],'w'), indent=1)" \
      "$out/probe_$n.json" 2>/dev/null && say "    $(tr -d '\n ' < "$out/probe_$n.json" | cut -c1-900)"
  done
fi

if [ -n "${TEST_FILTER:-}" ] && [ -x $build/tests/dexwrench_tests ]; then
  # CUDA tests of a build with BUILD_TESTING (CMAKE_EXTRA=-DBUILD_TESTING=ON).
  timeout "$(left 120)" $build/tests/dexwrench_tests --gtest_filter="$TEST_FILTER" --gtest_brief=1 > "$out/tests.log" 2>&1
  say "(t) tests '$TEST_FILTER': exit $? at ${SECONDS}s"; grep -E "PASSED|FAILED|Failure" "$out/tests.log" | head -20 | tee -a "$report"
fi

if wants rows; then
  # (r) Table V's rows (issue 16) on this machine in one run, backend auto: a row runs on the GPU
  # where its parts have CUDA twins (the backend column says). Every row with its pipeline's
  # batches (objects_per_batch): DexGraspNet's energies serve several objects a launch
  # (SynthesisSetup::objects), as its own code batches many objects, so the time per valid grasp
  # compares launches of the same objects. ROWS (default all five; ROW@BACKEND: that row on that
  # backend, e.g. bodex@cpu) picks rows; ROWS_SIZE the preset (medium).
  size=${ROWS_SIZE:-medium}
  export DEXWRENCH_CLI=$cli
  : > "$out/rows.md"
  timeout "$(left 560)" ${PYTHON:-python3} tools/bench/table5_rows.py --size "$size" \
    --rows "${ROWS:-ours,bodex,dgn,dgn_greedy,ours_anneal}" --set backend=auto --out /tmp/dw_rows >> "$out/rows.md" 2>&1
  say "(r) Table V rows ($size): at ${SECONDS}s"; grep -E "^\|" "$out/rows.md" | tee -a "$report"
fi

if wants bench; then
  # (a) synthesis alone: 100k poses in one launch (no evaluator; metrics with fewer directions).
  n=${SYNTH_OBJECTS:-5000}
  sets=(); for s in ${TABLE5_SET:-}; do case $s in object.count=*|batch=*|optimizer.*) sets+=(--set "$s");; esac; done
  rm -rf /tmp/dw_synth100k
  timeout "$(left 240)" "$cli" dataset tasks/paper/table5.json -q --set output=/tmp/dw_synth100k --set backend=$backend \
    "${sets[@]}" --set evaluator=null --set object.count="$n" --set objects_per_batch="$n" --set gws.metric_samples=2000 \
    > "$out/bench.log" 2>&1
  say "(a) synthesis alone, $n objects in one launch: exit $? at ${SECONDS}s"
  cp /tmp/dw_synth100k/summary.json "$out/bench_synthesis.json" 2>/dev/null && say "    $(figures "$out/bench_synthesis.json")"
  # (a) evaluation rate: the whole pipeline on a few objects, all cores simulating.
  e=${EVAL_OBJECTS:-48}
  rm -rf /tmp/dw_eval
  timeout "$(left 200)" "$cli" dataset tasks/paper/table5.json -q --set output=/tmp/dw_eval --set backend=$backend \
    "${sets[@]}" --set object.count="$e" --set objects_per_batch=16 >> "$out/bench.log" 2>&1
  say "(a) evaluation rate, $e objects: exit $? at ${SECONDS}s"
  cp /tmp/dw_eval/summary.json "$out/bench_eval.json" 2>/dev/null && say "    $(figures "$out/bench_eval.json")"
fi

if wants mpi; then
  # (c) two ranks on the one GPU give the grasps of one process (objects dealt dynamically).
  if [ -n "$mpirun" ] && ldd $build/plugins/libdexwrench_dataset.so 2>/dev/null | grep -q libmpi; then
    timeout "$(left 150)" ${PYTHON:-python3} plugins/dataset/dataset_check.py mpi --mpirun "$mpirun" --ranks 2 --objects 8 \
      --backend $backend > "$out/mpi.log" 2>&1
    say "(c) mpirun -np 2 on one GPU: exit $? at ${SECONDS}s: $(tail -1 "$out/mpi.log")"
  else
    say "(c) skipped: no MPI in this build or no mpirun ($(grep 'MPI support' "$out/build.log"))"
  fi
fi

if wants table5; then
  # (b) Table V, 100k grasps; resumed by the next call on a warm machine.
  # shellcheck disable=SC2086
  # TABLE5_SHARD=I/N makes only objects i % N == I: a session's 30 minutes of device time do not
  # hold the whole table, and the machine's disk does not outlive a session, so the table is made
  # shard by shard over sessions; each shard's summary comes back (tools/bench/table5_merge.py).
  sets=(); for s in ${TABLE5_SET:-}; do sets+=(--set "$s"); done
  # A shard writes a folder of its own, so that its summary and manifest cover only its objects.
  t5=$root/results/table5_gpu
  if [ -n "${TABLE5_SHARD:-}" ]; then sets+=(--shard "$TABLE5_SHARD"); t5=${t5}_shard${TABLE5_SHARD/\//of}; fi
  timeout "$(left 600)" "$cli" dataset tasks/paper/table5.json --set output=$t5 --set backend=$backend \
    "${sets[@]}" > "$out/table5.log" 2>&1
  code=$?
  [ -n "${TABLE5_SHARD:-}" ] && [ "$code" = 0 ] && cp $t5/manifest.json "$out/manifest-shard${TABLE5_SHARD/\//of}.json"
  have=$(ls $t5/objects 2>/dev/null | grep -c '\.npz$')
  say "(b) Table V: exit $code at ${SECONDS}s; $have objects on disk$([ "$code" = 124 ] && echo ' (stopped by the budget: call again on the warm machine to resume)')"
  if [ "$code" = 0 ]; then
    cp $t5/summary.json "$out/table5_summary.json"
    say "    $(figures "$out/table5_summary.json")"
    grep -E "^\|" "$out/table5.log" | tee -a "$report"
  fi
  grep -E "ETA" "$out/table5.log" | tail -1 | tr '\r' '\n' | tail -1 | tee -a "$report"
fi
say "done at ${SECONDS}s"
exit 0
