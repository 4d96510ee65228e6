#!/usr/bin/env python3
"""Whole-run parity of the CUDA backend against the CPU backend, pose by pose, on one machine
(the GPU machine): is a gap in a batch mean a systematic difference, or the optimization's own
sensitivity to float32 rounding?

  python3 tools/bench/synthesis_parity.py [--out results/parity] [--json F] [--batch 100]
          [--large 1000] [--perturbations 6] [--gpu-backend cuda]

For each hand (Allegro m = 4, Shadow m = 5; box_grasp, 500 iterations, the same queries on both
backends as synthesis_cuda.py):
  1. one fixed-seed run on each backend: per pose, how far the final poses are apart; the paired
     per-pose differences of the metrics, their mean and its standard error (a mean difference
     within 2 standard errors is what pose-level scatter alone gives);
  2. the same run with the translation step perturbed by 1e-5 .. 1e-4 of itself, on both
     backends: the spread of each batch mean under a perturbation far below float32's effect;
  3. the fixed-seed run with --large poses: the batch means with 10x less sampling noise.
"""
import argparse
import json
import math
import os

from run_utils import read_npy, run

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="results/parity")
parser.add_argument("--json", default=None)
parser.add_argument("--batch", type=int, default=100)
parser.add_argument("--large", type=int, default=1000, help="poses of the large-batch run (0: none)")
parser.add_argument("--perturbations", type=int, default=6)
parser.add_argument("--iterations", type=int, default=500)
parser.add_argument("--hands", default="allegro,shadow")
parser.add_argument("--gpu-backend", default="cuda", help="cpu: check this script on a machine without a GPU")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

GEOMETRY = ['geometry={"type":"geometry.bvh","sdf_resolution":64,"sdf_padding":0.03}',
            'penetration={"type":"penetration.bvh"}']
FINGERS = {"allegro": '["thumb","index","middle","ring"]', "shadow": '["thumb","index","middle","ring","little"]'}
METRICS = (("energy", "total_energy.npy", 1), ("epsilon", "epsilon.npy", 1), ("epsilon_t", "epsilon_t.npy", 1),
           ("penetration_mm", "penetration_depth.npy", 1e3))
PERTURBATIONS = [1e-5, -1e-5, 3e-5, -3e-5, 1e-4, -1e-4]


def synth(hand, backend, batch, tag, *extra):
    out = os.path.join(args.out, "%s_%s_%s" % (tag, hand, backend))
    backend = args.gpu_backend if backend == "cuda" else backend
    run("tasks/box_grasp.json", "batch=%d" % batch, "backend=" + backend, "optimizer.iterations=%d" % args.iterations,
        "hand.path=hands/%s/%s.json" % (hand, hand), "task.fingers=" + FINGERS[hand], *GEOMETRY, *extra, out=out)
    data = {name: [scale * x for x in read_npy(os.path.join(out, f))] for name, f, scale in METRICS}
    data["poses"] = read_npy(os.path.join(out, "poses.npy"))
    data["curve"] = read_npy(os.path.join(out, "energy_per_iteration.npy"))
    return data


def mean(v):
    return sum(v) / len(v)


def stderr(v):
    m = mean(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / max(1, len(v) - 1) / len(v))


results = {}
for hand in args.hands.split(","):
    r = results[hand] = {}
    print("## %s: %d poses x %d iterations, CPU (double) vs %s" % (
        hand, args.batch, args.iterations, "CUDA (float32)" if args.gpu_backend == "cuda" else args.gpu_backend))
    cpu, gpu = synth(hand, "cpu", args.batch, "fixed"), synth(hand, "cuda", args.batch, "fixed")
    B, D = args.batch, len(cpu["poses"]) // args.batch
    # How far apart the final poses are: the largest coordinate difference per pose.
    apart = [max(abs(a - b) for a, b in zip(cpu["poses"][i * D:(i + 1) * D], gpu["poses"][i * D:(i + 1) * D]))
             for i in range(B)]
    bins = [(1e-4, "< 1e-4"), (1e-3, "1e-4 .. 1e-3"), (1e-2, "1e-3 .. 1e-2"), (math.inf, ">= 1e-2")]
    counts, low = [], 0.0
    for high, label in bins:
        counts.append((label, sum(1 for x in apart if low <= x < high)))
        low = high
    print("final poses apart (largest coordinate difference, per pose): " +
          ", ".join("%s: %d" % c for c in counts))
    close = [i for i in range(B) if apart[i] < 1e-3]
    # Where the mean-cost curves part (relative 1e-4 and 1e-3).
    curve_a, curve_b = cpu["curve"], gpu["curve"]
    parts = {}
    for tol in (1e-4, 1e-3):
        parts[tol] = next((i for i, (a, b) in enumerate(zip(curve_a, curve_b)) if abs(a - b) > tol * abs(a)), None)
    print("mean-cost curves part at iteration %s (1e-4) and %s (1e-3) of %d" % (parts[1e-4], parts[1e-3],
                                                                               len(curve_a) - 1))
    r["apart"] = dict(counts)
    r["per_pose"] = {"apart": apart, "cpu": {n: cpu[n] for n, _, _ in METRICS}, "gpu": {n: gpu[n] for n, _, _ in METRICS}}
    r["curves_part"] = {str(k): v for k, v in parts.items()}
    print("\n| quantity | CPU mean | GPU mean | relative | paired mean difference | its standard error | "
          "difference over poses < 1e-3 apart (%d) |" % len(close))
    print("| --- | --- | --- | --- | --- | --- | --- |")
    r["fixed"] = {}
    for name, _, _ in METRICS:
        d = [b - a for a, b in zip(cpu[name], gpu[name])]
        a, b = mean(cpu[name]), mean(gpu[name])
        near = mean([d[i] for i in close]) if close else float("nan")
        r["fixed"][name] = {"cpu": a, "gpu": b, "difference": mean(d), "stderr": stderr(d), "close_difference": near}
        print("| %s | %.5g | %.5g | %.2e | %+.3g | %.3g | %+.3g |" % (name, a, b, abs(a - b) / max(abs(a), 1e-12),
                                                                     mean(d), stderr(d), near))

    if args.perturbations:
        print("\nBatch means with the translation step perturbed (step x (1 + e), e in %s):" %
              PERTURBATIONS[:args.perturbations])
        print("| quantity | CPU min | CPU max | GPU min | GPU max |")
        print("| --- | --- | --- | --- | --- |")
        spread = {"cpu": {}, "cuda": {}}
        for backend, fixed in (("cpu", cpu), ("cuda", gpu)):
            for name, _, _ in METRICS:
                spread[backend][name] = [mean(fixed[name])]
            for k, e in enumerate(PERTURBATIONS[:args.perturbations]):
                s = synth(hand, backend, args.batch, "perturbed%d" % k, "optimizer.step_translation=%.10g" % (1e-3 * (1 + e)))
                for name, _, _ in METRICS:
                    spread[backend][name].append(mean(s[name]))
        for name, _, _ in METRICS:
            c, g = spread["cpu"][name], spread["cuda"][name]
            print("| %s | %.5g | %.5g | %.5g | %.5g |" % (name, min(c), max(c), min(g), max(g)))
        r["perturbed"] = spread

    if args.large:
        print("\n%d poses, fixed seed:" % args.large)
        print("| quantity | CPU | GPU | relative | paired mean difference | its standard error |")
        print("| --- | --- | --- | --- | --- | --- |")
        big = (synth(hand, "cpu", args.large, "large"), synth(hand, "cuda", args.large, "large"))
        r["large"] = {}
        for name, _, _ in METRICS:
            d = [b - a for a, b in zip(big[0][name], big[1][name])]
            a, b = mean(big[0][name]), mean(big[1][name])
            r["large"][name] = {"cpu": a, "gpu": b, "difference": mean(d), "stderr": stderr(d)}
            print("| %s | %.5g | %.5g | %.2e | %+.3g | %.3g |" % (name, a, b, abs(a - b) / max(abs(a), 1e-12),
                                                                 mean(d), stderr(d)))
    print()

if args.json:
    with open(args.json, "w") as f:
        json.dump(results, f, indent=1)
