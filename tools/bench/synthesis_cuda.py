#!/usr/bin/env python3
"""The CUDA backend of synthesis against the CPU backend, side by side on one machine
(the GPU machine): speed, GPU memory, per-stage breakdown, and the parity of a whole
fixed-seed run.

  python3 tools/bench/synthesis_cuda.py [--out results/bench_cuda] [--json F]
          [--throughput 10000] [--cpu-throughput 1000]

Both backends use the same object queries (geometry.bvh with a 64-cell distance grid,
penetration.bvh), so they compute the same function; the GPU in float32.
"""
import argparse
import json
import os

from run_utils import run

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="results/bench_cuda")
parser.add_argument("--json", default=None)
parser.add_argument("--throughput", type=int, default=10000)
parser.add_argument("--cpu-throughput", type=int, default=1000)
parser.add_argument("--gpu-backend", default="cuda", help="cpu: check this script on a machine without a GPU")
parser.add_argument("--iterations", type=int, default=500)
parser.add_argument("--objects", type=int, default=49, help="objects of the one-batch dataset row")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

GEOMETRY = ['geometry={"type":"geometry.bvh","sdf_resolution":64,"sdf_padding":0.03}',
            'penetration={"type":"penetration.bvh"}']
HANDS = (("allegro", '["thumb","index","middle","ring"]'),
         ("shadow", '["thumb","index","middle","ring","little"]'))
results = {"speed": [], "throughput": [], "parity": []}


def synth(hand, fingers, backend, batch, tag, *extra):
    backend = args.gpu_backend if backend == "cuda" else backend
    s, wall = run("tasks/box_grasp.json", "batch=%d" % batch, "backend=" + backend,
                  "optimizer.iterations=%d" % args.iterations,
                  "hand.path=hands/%s/%s.json" % (hand, hand), "task.fingers=" + fingers,
                  *GEOMETRY, *extra, out=os.path.join(args.out, "%s_%s_%s" % (tag, hand, backend)))
    return s, wall


print("## 100 poses x %d iterations, K = 100 (box_grasp)" % args.iterations)
print("| hand | m | backend | synthesis (s) | per iteration (ms) | GPU memory, ours (MB) | card in use (MB) | ratio CPU/GPU |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for hand, fingers in HANDS:
    cpu, _ = synth(hand, fingers, "cpu", 100, "speed")
    gpu, _ = synth(hand, fingers, "cuda", 100, "speed")
    for label, s in (("cpu", cpu), ("cuda", gpu)):
        t = s["timing"]
        c = t.get("cuda", {})
        ratio = cpu["timing"]["synthesis_seconds"] / gpu["timing"]["synthesis_seconds"]
        print("| %s | %d | %s | %.3f | %.2f | %s | %s | %s |" % (
            hand, len(s["fingers"]), label, t["synthesis_seconds"],
            1e3 * t["synthesis_seconds"] / max(1, s["optimizer"]["iterations"]),
            "%.0f" % c["gpu_memory_mb"] if c else "-", "%.0f" % c["gpu_card_memory_mb"] if c else "-",
            "%.1fx" % ratio if label == "cuda" else ""))
    results["speed"].append({"hand": hand, "cpu": cpu["timing"], "cuda": gpu["timing"]})
    # Parity: the same seed on both backends; final energies and metrics (batch means).
    row = {"hand": hand}
    for key in ("energy_end", "epsilon_mean", "epsilon_t_mean", "penetration_mm_mean", "fingers_touching_mean"):
        a, b = cpu["metrics"][key], gpu["metrics"][key]
        row[key] = {"cpu": a, "cuda": b, "relative": abs(a - b) / max(abs(a), 1e-12)}
    results["parity"].append(row)

print("\n## Per-stage device time of one evaluation (ms, median of 20): the gradient at the 100 poses,"
      " and the costs of all line-search candidates at once")
for entry in results["speed"]:
    c = entry["cuda"].get("cuda", {})
    if not c:
        print("- %s: no CUDA timings (this run had no GPU)" % entry["hand"])
        continue
    for kind in ("stages_ms_with_gradient", "stages_ms_cost_only"):
        stages = c[kind]
        rows = c.get(kind.replace("stages_ms_", "stages_rows_"), 0)
        print("- %s, %s (%d rows): %s; total %.3f" % (entry["hand"], kind.replace("stages_ms_", "").replace("_", " "), rows,
                                            ", ".join("%s %.3f" % kv for kv in stages.items()),
                                            sum(stages.values())))

print("\n## Parity of a whole fixed-seed run (100 poses, batch means, CPU double vs GPU float32)")
print("| hand | quantity | CPU | CUDA | relative difference |")
print("| --- | --- | --- | --- | --- |")
for row in results["parity"]:
    for key, v in row.items():
        if key == "hand":
            continue
        print("| %s | %s | %.5g | %.5g | %.2e |" % (row["hand"], key, v["cpu"], v["cuda"], v["relative"]))

print("\n## Throughput through %d iterations (Shadow, m = 5, K = 100)" % args.iterations)
print("| backend | poses | synthesis (s) | poses per second | GPU memory, ours (MB) |")
print("| --- | --- | --- | --- | --- |")
hand, fingers = HANDS[1]
for backend, batch in (("cuda", args.throughput), ("cpu", args.cpu_throughput)):
    s, _ = synth(hand, fingers, backend, batch, "throughput", "gws.metric_samples=1000")
    t = s["timing"]
    rate = batch / t["synthesis_seconds"]
    mem = "%.0f" % t["cuda"]["gpu_memory_mb"] if "cuda" in t else "-"
    print("| %s | %d | %.2f | %.0f | %s |" % (backend, batch, t["synthesis_seconds"], rate, mem))
    results["throughput"].append({"backend": backend, "batch": batch, "timing": t})

# A dataset layout: every procedural object (49 YCB stand-ins), 100 poses each, in one batch on
# the GPU (one optimization; geometry.bvh queries all objects in one launch).
print("\n## Several objects in one batch (Shadow, %d objects x 100 poses, %d iterations, GPU)" % (args.objects, args.iterations))
out = os.path.join(args.out, "dataset")
s, wall = run("tasks/box_grasp.json", "batch=100", "backend=" + args.gpu_backend,
              "optimizer.iterations=%d" % args.iterations, "hand.path=hands/shadow/shadow.json",
              "task.fingers=" + HANDS[1][1], *GEOMETRY, "gws.metric_samples=1000",
              'object={"type":"object.procedural","count":%d,"seed":0}' % args.objects, "object_count=0", out=out,
              summary="objects.json")
first = s["objects"][0]["folder"]
with open(os.path.join(out, first, "summary.json")) as f:
    t = json.load(f)["timing"]
poses = 100 * len(s["objects"])
touching = sum(o["metrics"]["fingers_touching_mean"] for o in s["objects"]) / len(s["objects"])
print("| objects | poses | synthesis (s) | poses per second | GPU memory, ours (MB) | mean fingers touching | whole run (s) |")
print("| --- | --- | --- | --- | --- | --- | --- |")
print("| %d | %d | %.2f | %.0f | %s | %.2f | %.1f |" % (
    len(s["objects"]), poses, s["synthesis_seconds"], poses / s["synthesis_seconds"],
    "%.0f" % t["cuda"]["gpu_memory_mb"] if "cuda" in t else "-", touching, wall))
results["dataset"] = {"objects": len(s["objects"]), "poses": poses, "synthesis_seconds": s["synthesis_seconds"],
                      "timing": t, "wall_seconds": wall}

if args.json:
    with open(args.json, "w") as f:
        json.dump(results, f, indent=1)
