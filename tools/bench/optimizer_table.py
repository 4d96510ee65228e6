#!/usr/bin/env python3
"""Energy per iteration of each optimizer on one task (box_grasp, Allegro), side by side.

  python3 tools/bench/optimizer_table.py [--batch 20] [--out results/optimizers]
"""
import argparse
import json
import os

from run_utils import read_npy, run

parser = argparse.ArgumentParser()
parser.add_argument("--batch", type=int, default=20)
parser.add_argument("--task", default="tasks/box_grasp.json")
parser.add_argument("--out", default="results/optimizers")
args = parser.parse_args()

optimizers = [
    ("greedy_gd", {"type": "optimizer.greedy_gd", "iterations": 500, "monotone": False}),
    ("greedy_gd monotone", {"type": "optimizer.greedy_gd", "iterations": 500, "monotone": True}),
    ("ceres L-BFGS", {"type": "optimizer.ceres", "iterations": 200}),
    ("nlopt LD_LBFGS", {"type": "optimizer.nlopt", "algorithm": "LD_LBFGS", "max_evaluations": 1000}),
    ("nlopt LD_MMA", {"type": "optimizer.nlopt", "algorithm": "LD_MMA", "max_evaluations": 1000}),
    ("nlopt LN_BOBYQA", {"type": "optimizer.nlopt", "algorithm": "LN_BOBYQA", "max_evaluations": 2000}),
]
print("Mean total energy over %d poses of %s; 'iteration' is each optimizer's own (see its README)."
      % (args.batch, args.task))
print("| optimizer | start | 10% | 25% | 50% | end | iterations | pose evaluations | time (s) | epsilon_t | MP mean (mm) |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for name, block in optimizers:
    out = os.path.join(args.out, name.replace(" ", "_"))
    s, wall = run(args.task, "batch=%d" % args.batch, "optimizer=" + json.dumps(block), out=out)
    curve = read_npy(os.path.join(out, "energy_per_iteration.npy"))
    at = lambda f: curve[min(len(curve) - 1, int(f * (len(curve) - 1)))]
    print("| %s | %.1f | %.1f | %.1f | %.1f | %.2f | %d | %d | %.2f | %.3f | %.2f |" % (
        name, curve[0], at(0.1), at(0.25), at(0.5), s["metrics"]["energy_end"], s["optimizer"]["iterations"],
        s["optimizer"]["evaluations"], s["timing"]["synthesis_seconds"], s["metrics"]["epsilon_t_mean"],
        s["metrics"]["penetration_mm_mean"]))
