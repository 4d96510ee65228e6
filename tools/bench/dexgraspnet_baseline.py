"""DexGraspNet against ours on one object with the Shadow hand (issue 16, docs/baselines.md):
simulation success (evaluator.mujoco, community protocol), synthesis CPU time (the process's,
OMP_NUM_THREADS=1) and CPU time per valid grasp for four pairings of energy and optimizer, run one after another on the CPU:

  DexGraspNet (its energy, initialization and annealing)   tasks/baselines/dexgraspnet.json
  DexGraspNet energy with our optimizer (greedy_gd)        ... --set optimizer=greedy_gd
  (--rows dgn_greedy_long: the same with 6000 iterations, DexGraspNet's budget)
  ours (tasks/box_grasp.json, Shadow)                      tasks/box_grasp.json
  ours with annealing                                       ... --set optimizer=annealing

  OMP_NUM_THREADS=1 nice -n 19 /usr/bin/python3 tools/bench/dexgraspnet_baseline.py [--poses 20]
      [--object box|cylinder|procedural] [--out results/baselines/bench] [--rows all|dgn,ours,...]
Prints a markdown table; each run folder stays under --out.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import run  # noqa: E402

SHADOW = "hand.path=hands/shadow/shadow.json"
OBJECTS = {
    "box": [],
    "cylinder": ['object={"type": "object.shape", "shape": "cylinder", "radius": 0.03, "height": 0.12, "name": "cylinder"}'],
    "procedural": ['object={"type": "object.procedural", "count": 1}'],
}
GREEDY = 'optimizer={"type": "optimizer.greedy_gd", "iterations": 500, "monotone": false}'
ANNEAL = 'optimizer={"type": "optimizer.annealing", "iterations": 6000}'
GREEDY_LONG = 'optimizer={"type": "optimizer.greedy_gd", "iterations": 6000, "monotone": false}'
ROWS = {
    "dgn": ("DexGraspNet: its energy + annealing (6000 it.)", "tasks/baselines/dexgraspnet.json", []),
    "dgn_greedy": ("DexGraspNet energy + our greedy_gd (500 it.)", "tasks/baselines/dexgraspnet.json", [GREEDY]),
    "dgn_greedy_long": ("DexGraspNet energy + our greedy_gd (6000 it.)", "tasks/baselines/dexgraspnet.json", [GREEDY_LONG]),
    "ours": ("ours: task energy + greedy_gd (500 it.)", "tasks/box_grasp.json", [SHADOW]),
    "ours_anneal": ("ours energy + annealing (6000 it.)", "tasks/box_grasp.json", [SHADOW, ANNEAL]),
}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=20)
    parser.add_argument("--object", default="box", choices=sorted(OBJECTS))
    parser.add_argument("--out", default="results/baselines/bench")
    parser.add_argument("--rows", default="all")
    args = parser.parse_args()
    keys = [k for k in ROWS if k != "dgn_greedy_long"] if args.rows == "all" else args.rows.split(",")
    print("| method | poses | SS % | synthesis CPU s | CPU s per valid grasp | wall s | energy start -> end | MP mean mm | fingers touching |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for key in keys:
        label, pipeline, sets = ROWS[key]
        out = os.path.join(args.out, args.object, key)
        summary, _ = run(pipeline, *sets, *OBJECTS[args.object], "batch=%d" % args.poses, out=out)
        m = summary["metrics"]
        # CPU time: on a shared machine the wall time says more about the others' load.
        seconds = summary["timing"]["synthesis_cpu_seconds"]
        wall = summary["timing"]["synthesis_seconds"]
        valid = round(summary["evaluation"]["success_rate"] * args.poses / 100)
        per_valid = "%.2f" % (seconds / valid) if valid else "- (none valid)"
        print("| %s | %d | %.1f | %.1f | %s | %.0f | %.3g -> %.3g | %.2f | %.2f |" % (
            label, args.poses, summary["evaluation"]["success_rate"], seconds, per_valid, wall,
            m["energy_start"], m["energy_end"], m["penetration_mm_mean"], m["fingers_touching_mean"]), flush=True)
        with open(os.path.join(out, "bench_row.json"), "w") as f:
            json.dump({"row": key, "label": label, "poses": args.poses, "metrics": m, "cpu_seconds": seconds, "seconds": wall,
                       "evaluation": summary["evaluation"]}, f)


if __name__ == "__main__":
    main()
