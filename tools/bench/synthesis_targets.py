#!/usr/bin/env python3
"""Issue targets of synthesis, measured side by side in one run on this machine:

  1. 100 poses x 500 iterations, K = 100 (Allegro m = 4, Shadow m = 5): wall time of synthesis.
  2. Knob and lift tasks with and without the task energy (the paper's Baseline row):
     epsilon_t and mean penetration depth of the final poses.

  python3 tools/bench/synthesis_targets.py [--batch 100] [--out results/bench]
"""
import argparse
import os

from run_utils import run

parser = argparse.ArgumentParser()
parser.add_argument("--batch", type=int, default=100)
parser.add_argument("--out", default="results/bench")
parser.add_argument("--support", action="store_true",
                    help="also Eq. 3's epsilon_t by the support function (gws.epsilon_support; ~40 ms a pose)")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)
batch = "batch=%d" % args.batch

print("## Speed: %d poses x 500 iterations, K = 100, CPU backend" % args.batch)
print("| hand | task | m | synthesis (s) | whole run (s) | evaluations |")
print("| --- | --- | --- | --- | --- | --- |")
for hand, fingers in (("allegro", '["thumb","index","middle","ring"]'),
                      ("shadow", '["thumb","index","middle","ring","little"]')):
    s, wall = run("tasks/box_grasp.json", batch, "hand.path=hands/%s/%s.json" % (hand, hand),
                  "task.fingers=" + fingers, out=os.path.join(args.out, "speed_" + hand))
    print("| %s | box_grasp | %d | %.2f | %.2f | %d |" % (hand, len(s["fingers"]), s["timing"]["synthesis_seconds"],
                                                       wall, s["optimizer"]["evaluations"]))

print("\n## Task energy against the Baseline (no E_t), Allegro")
extra = ("gws.epsilon_support=true",) if args.support else ()
print("| task | run | epsilon_t |%s epsilon | MP mean (mm) | MP max (mm) | fingers touching |" %
      (" epsilon_t (Eq. 3, support function) | poses with it 0 |" if args.support else ""))
print("| --- | --- | --- |%s --- | --- | --- | --- |" % (" --- | --- |" if args.support else ""))
for task in ("knob_turn", "lift_box", "box_grasp", "cylinder_grasp", "push_button"):
    for label, weight in (("ours (E_t)", 1), ("baseline", 0)):
        s, _ = run("tasks/%s.json" % task, batch, "energies[0].weight=%g" % weight, *extra,
                   out=os.path.join(args.out, "%s_%s" % (task, "ours" if weight else "baseline")))
        m = s["metrics"]
        support = ""
        if args.support:
            zeros = sum(1 for e in s["per_pose"]["epsilon_t_support"] if e < 1e-8)
            support = " %.4f | %d of %d |" % (m["epsilon_t_support_mean"], zeros, len(s["per_pose"]["epsilon_t_support"]))
        print("| %s | %s | %.3f |%s %.3f | %.2f | %.2f | %.2f / %d |" % (
            task, label, m["epsilon_t_mean"], support, m["epsilon_mean"], m["penetration_mm_mean"],
            m["penetration_mm_max"], m["fingers_touching_mean"], len(s["fingers"])))
