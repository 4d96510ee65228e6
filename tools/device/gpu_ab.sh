#!/usr/bin/env bash
# Runs on the GPU machine: a kernel change measured against the tree it applies to, in one
# call on one machine (timings of separate calls differ by up to a third). Here, first:
#   git diff main BRANCH > tools/device/ab.patch     (untracked, so that it travels; delete it after)
# then, with the device tool (carry [".device"]):
#   bash tools/device/gpu_ab.sh tools/device/ab.patch
# (A) `gpu_dataset.sh probe` on the tree as it is, (B) the patch applied, the CUDA tests of
# TEST_FILTER (default the support, task-energy and synthesis ones) and the same probe, then
# the patch taken back out and the tree rebuilt (so that Table V shards can follow on the warm
# machine with SKIP_BUILD=1). PROBE_SET_B: extra --set arguments for B's probe; PROBE_SET_C:
# a third probe C of the patched build with these (e.g. "energies[0].fused=false"). Results:
# $OUT/a, $OUT/b, $OUT/c (report.md, probe_N.json: the stage timings), $OUT/ab.md (the
# iterations side by side).
set -uo pipefail
patch=${1:?usage: gpu_ab.sh PATCH}
out=${OUT:-/tmp/dexwrench-out}
here=$(dirname "${BASH_SOURCE[0]}")
mkdir -p "$out/a" "$out/b" "$out/c"
cp "$patch" /tmp/ab.patch
filter=${TEST_FILTER:-Pcf.*:Sfc.*:EnergyCuda.*:CudaSynthesis.*}

BUDGET=${BUDGET_A:-250} OUT=$out/a CMAKE_EXTRA="-DBUILD_TESTING=ON ${CMAKE_EXTRA:-}" bash "$here/gpu_dataset.sh" probe > "$out/a/stdout.txt" 2>&1
echo "A: exit $?"
(git apply /tmp/ab.patch 2> /dev/null || patch -p1 < /tmp/ab.patch > /dev/null) || { echo "the patch does not apply"; exit 1; }
BUDGET=${BUDGET_B:-300} OUT=$out/b CMAKE_EXTRA="-DBUILD_TESTING=ON ${CMAKE_EXTRA:-}" TEST_FILTER=$filter PROBE_SET=${PROBE_SET_B:-} \
  bash "$here/gpu_dataset.sh" probe > "$out/b/stdout.txt" 2>&1
echo "B: exit $?"
grep -E "^\(t\)|PASSED|FAILED" "$out/b/report.md"
if [ -n "${PROBE_SET_C:-}" ]; then
  BUDGET=${BUDGET_C:-150} OUT=$out/c SKIP_BUILD=1 PROBE_SET=$PROBE_SET_C bash "$here/gpu_dataset.sh" probe > "$out/c/stdout.txt" 2>&1
  echo "C ($PROBE_SET_C): exit $?"
fi
(git apply -R /tmp/ab.patch 2> /dev/null || patch -R -p1 < /tmp/ab.patch > /dev/null) && echo "patch taken out"
# Rebuilt through gpu_dataset.sh, whose environment finds the carried libraries (a bare
# `cmake --build` fails to link the tests there: no -ltinyxml on its default paths).
BUDGET=120 OUT=/tmp/ab_rebuild CMAKE_EXTRA="-DBUILD_TESTING=ON ${CMAKE_EXTRA:-}" bash "$here/gpu_dataset.sh" none > /dev/null 2>&1
echo "rebuilt without the patch: exit $?"

${PYTHON:-python3} - "$out" > "$out/ab.md" <<'EOF'
import glob, json, sys
out = sys.argv[1]
def stages(side):
    files = glob.glob(f"{out}/{side}/probe_*.json")
    return json.load(open(files[0])).get("cuda", {}) if files else {}
sides = [("A (tree)", stages("a")), ("B (patch)", stages("b"))]
if stages("c"):
    sides.append(("C (patch, PROBE_SET_C)", stages("c")))
print("| | " + " | ".join(name for name, _ in sides) + " |")
print("| --- |" + " --- |" * len(sides))
print("| iteration ms | " + " | ".join(str(side.get("iteration_ms", "-")) for _, side in sides) + " |")
for kind in ("stages_ms_cost_only", "stages_ms_with_gradient"):
    for stage in sorted(set().union(*(side.get(kind, {}) for _, side in sides))):
        print("| %s %s | " % (kind[10:], stage) +
              " | ".join("%.3f" % side.get(kind, {}).get(stage, float("nan")) for _, side in sides) + " |")
EOF
cat "$out/ab.md"
