#!/usr/bin/env python3
"""Do our grasps hold under other reasonable readings of the community protocol, or only under ours?

An outside check runs its own MuJoCo scene from the protocol's text (shared/reference's
"Simulation evaluation in MuJoCo": kp "about 5", Shadow's force range +-3, 10 x the mass for 500
steps, 5 cm and 15 deg, ...), and where the text leaves room it may choose differently from us.
This synthesizes Shadow force-closure grasps once (tasks/box_grasp.json: the box and procedural
objects, the Table V hand and energies) and re-evaluates the same grasps under each reading with
`dexwrench eval --set evaluator.KEY=VALUE`, printing SS and the verdicts that changed.

  python3 tools/bench/protocol_readings.py [--hand shadow] [--box-poses 40] [--objects 8] [--object-poses 20]
                                           [--threads 2] [--out results/protocol_readings] [--reuse]
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import CLI, read_npy, run  # noqa: E402
from evaluation_speed import folders  # noqa: E402

# (reading, why an outside check might choose it, evaluator overrides)
READINGS = [
    ("ours (the defaults)", "the community protocol as evaluator.mujoco reads it", []),
    ("force range 3 N m", "the protocol's Shadow actuators: force range +-3 (ours 2 for every hand)", ["force_limit=3"]),
    ("kp 3", "'kp about 5': weaker", ["kp=3"]),
    ("kp 8", "'kp about 5': stronger", ["kp=8"]),
    ("2 cm limit", "the stricter displacement of task benchmarks", ["max_translation=0.02"]),
    ("10 deg limit", "a stricter turn", ["max_rotation_deg=10"]),
    ("1,000 steps a load", "each force held twice as long (8 s)", ["steps=1000"]),
    ("force 20 x mass", "twice the load", ["force=2"]),
    ("object 30 g", "the light end of the protocol's 0.03-0.1 kg (force 10 x mass = 0.3 N)", ["object_mass=0.03"]),
    ("half the timestep", "0.002 s, every phase and load as long in time", ["timestep=0.002", "phase_steps=200",
                                                                            "steps=1000", "check_every=100"]),
    ("check every 10 steps", "motion checked more often (a brief slip counts)", ["check_every=10"]),
    ("implicit integrator", "MuJoCo 3's implicitfast is not in 2.2.2; implicit is the nearest", ["integrator=implicit"]),
    ("friction 0.6", "the protocol's tangential friction (ours: the task's 0.5)", ["mu=0.6"]),
    ("friction 0.4", "a lower tangential friction than the task's 0.5", ["mu=0.4"]),
    ("torsional 0.01", "half the torsional friction", ["torsional_friction=0.01"]),
]


def evaluate(src, dst, sets, threads):
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)
    args = [CLI, "eval", dst, "-q", "--set", "evaluator.threads=%d" % threads]
    for s in sets:
        args += ["--set", "evaluator." + s]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(" ".join(args) + "\n" + done.stdout + done.stderr)
    return [bool(x) for x in read_npy(os.path.join(dst, "sim_success.npy"))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hand", default="shadow", help="a folder of hands/ (shadow, allegro, leap)")
    ap.add_argument("--box-poses", type=int, default=40)
    ap.add_argument("--objects", type=int, default=8)
    ap.add_argument("--object-poses", type=int, default=20)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="results/protocol_readings")
    ap.add_argument("--reuse", action="store_true", help="keep the synthesized run folders already in --out")
    a = ap.parse_args()
    hand = "hand.path=hands/%s/%s.json" % (a.hand, a.hand)
    cases = [("box", [hand, "batch=%d" % a.box_poses]),
             ("procedural", [hand, "batch=%d" % a.object_poses,
                             'object={"type":"object.procedural","count":%d}' % a.objects, "object_count=0"])]
    runs = []
    for i, (case, sets) in enumerate(cases):
        out = os.path.join(a.out, "run%d" % i)
        if not (a.reuse and os.path.exists(out)):
            several = any(s.startswith("object_count=") for s in sets)
            run("tasks/box_grasp.json", *sets, "evaluator=null", out=out,
                summary="objects.json" if several else "summary.json")
        runs += [(case, d) for d in folders(out)]
    print("%s force-closure grasps (tasks/box_grasp.json: %d on the box, %d procedural objects x %d), the same "
          "grasps re-evaluated under each reading (`dexwrench eval --set evaluator.KEY=VALUE`)." % (
              a.hand, a.box_poses, a.objects, a.object_poses))
    print("| reading | why | overrides | SS box (%) | SS procedural (%) | SS all (%) | verdicts changed (lost / won) |")
    print("|---|---|---|---|---|---|---|")
    base = None
    for name, why, sets in READINGS:
        verdicts = []
        for j, (case, d) in enumerate(runs):
            verdicts += [(case, v) for v in evaluate(d, os.path.join(a.out, "eval", "%02d_%d" % (READINGS.index(
                (name, why, sets)), j)), sets, a.threads)]
        if base is None:
            base = verdicts

        def ss(case):
            vs = [v for c, v in verdicts if case in (None, c)]
            return 100.0 * sum(vs) / len(vs)
        lost = sum(1 for (_, b), (_, v) in zip(base, verdicts) if b and not v)
        won = sum(1 for (_, b), (_, v) in zip(base, verdicts) if v and not b)
        print("| %s | %s | %s | %.1f | %.1f | %.1f | %d (%d / %d) |" % (
            name, why, " ".join("`%s`" % s for s in sets) or "-", ss("box"), ss("procedural"), ss(None),
            lost + won, lost, won), flush=True)


if __name__ == "__main__":
    main()
