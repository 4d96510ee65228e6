#!/usr/bin/env python3
"""Evaluation speed of Shadow force-closure grasps, the old evaluator against the new in one run
(issue 15: >= 200 grasps/s on 16 cores, i.e. <= 80 ms of CPU a grasp on one core).

Synthesizes (or reuses, --reuse) Shadow grasps on the box of tasks/box_grasp.json and on procedural
objects, then re-evaluates every run folder twice with `dexwrench eval --set evaluator.threads=1`:
"old" with evaluator.cull=false (every pair MuJoCo's bounding spheres let through goes to its convex
collider), "new" with the defaults. Prints, per case, the evaluator's CPU ms per grasp on one thread
(summary evaluation.cpu_per_pose_ms: the process's CPU time across the evaluate call), the projection to
--cores cores (cores / CPU seconds a grasp: no other load, no parallel loss), and the agreement: verdicts
that differ and the largest difference of the object's motion and of the penetration. --dataset DIR
adds a finished `dexwrench dataset` folder run twice (DIR-old with evaluator.cull=false, DIR-new): its
grasps must be equal, and its simulation results are compared the same way.

  python3 tools/bench/evaluation_speed.py [--box-poses 120] [--objects 10] [--object-poses 30]
                                          [--cores 16] [--out results/bench_eval_speed] [--reuse]
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import CLI, read_npy, run  # noqa: E402

SIM = ("sim_success", "sim_translation", "sim_rotation", "sim_penetration")


def folders(out):
    """The run folders of a synthesis output: itself, or one per object (objects.json)."""
    index = os.path.join(out, "objects.json")
    if not os.path.exists(index):
        return [out]
    with open(index) as f:
        return [os.path.join(out, o["folder"]) for o in json.load(f)["objects"]]


def evaluate(src, dst, sets):
    """Copies run folder src to dst, re-evaluates it on one thread; returns (CPU s, arrays)."""
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)
    args = [CLI, "eval", dst, "-q", "--set", "evaluator.threads=1"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)
    with open(os.path.join(dst, "summary.json")) as f:
        cpu = json.load(f)["evaluation"]["cpu_seconds"]
    return cpu, {k: read_npy(os.path.join(dst, k + ".npy")) for k in SIM}


def compare(old, new):
    """Verdicts that differ, largest |difference| of translation (m), rotation (rad), penetration (m)."""
    differ = sum(bool(a) != bool(b) for a, b in zip(old["sim_success"], new["sim_success"]))
    worst = [max((abs(a - b) for a, b in zip(old[k], new[k])), default=0.0) for k in SIM[1:]]
    return differ, worst


def row(case, grasps, cpu_old, cpu_new, held, differ, worst, cores):
    ms_old, ms_new = 1e3 * cpu_old / grasps, 1e3 * cpu_new / grasps
    largest = "%.1e m, %.1e rad, %.1e m" % tuple(worst) if worst else "(above)"
    print("| %s | %d | %.1f | %.1f | %.1f | %.0f | %.0f | %.2fx | %d | %s |" % (
        case, grasps, 100.0 * held / grasps, ms_old, ms_new, cores * 1e3 / ms_old, cores * 1e3 / ms_new,
        ms_old / ms_new, differ, largest))


def dataset_arrays(folder):
    """Every object file's grasps and simulation results, keyed by object file."""
    out = {}
    objects = os.path.join(folder, "objects")
    for name in sorted(os.listdir(objects)):
        with zipfile.ZipFile(os.path.join(objects, name)) as z:
            out[name] = {k: z.read(k + ".npy") for k in ("grasp",) + SIM}
    return out


def npy_values(data):
    header = int.from_bytes(data[8:10], "little")
    body = data[10 + header:]
    return list(struct.unpack("<%dd" % (len(body) // 8), body))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--box-poses", type=int, default=120)
    ap.add_argument("--objects", type=int, default=10)
    ap.add_argument("--object-poses", type=int, default=30)
    ap.add_argument("--cores", type=int, default=16)
    ap.add_argument("--out", default="results/bench_eval_speed")
    ap.add_argument("--reuse", action="store_true", help="keep the synthesized run folders already in --out")
    ap.add_argument("--dataset", help="prefix of two finished dataset folders PREFIX-old and PREFIX-new")
    a = ap.parse_args()
    hand = "hand.path=hands/shadow/shadow.json"
    cases = [("Shadow, box", [hand, "batch=%d" % a.box_poses]),
             ("Shadow, %d procedural objects" % a.objects,
              [hand, "batch=%d" % a.object_poses,
               'object={"type":"object.procedural","count":%d}' % a.objects, "object_count=0"])]
    print("CPU ms a grasp on one thread (dexwrench eval, evaluator.threads=1); grasps/s projected to %d cores"
          " = %d / CPU s a grasp. old: evaluator.cull=false; new: the defaults." % (a.cores, a.cores))
    print("| case | grasps | SS (%) | old ms | new ms | old grasps/s | new grasps/s | speed-up | verdicts "
          "differing | largest difference (motion, turn, penetration) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    total = [0, 0.0, 0.0, 0, 0]
    for i, (case, sets) in enumerate(cases):
        out = os.path.join(a.out, "run%d" % i)
        if not (a.reuse and os.path.exists(out)):
            several = any(s.startswith("object_count=") for s in sets)
            run("tasks/box_grasp.json", *sets, out=out, summary="objects.json" if several else "summary.json")
        cpu_old = cpu_new = 0.0
        grasps = held = differ = 0
        worst = [0.0, 0.0, 0.0]
        for j, d in enumerate(folders(out)):
            c_old, old = evaluate(d, os.path.join(a.out, "old", "%d_%d" % (i, j)), ["evaluator.cull=false"])
            c_new, new = evaluate(d, os.path.join(a.out, "new", "%d_%d" % (i, j)), [])
            n, w = compare(old, new)
            cpu_old, cpu_new, differ = cpu_old + c_old, cpu_new + c_new, differ + n
            grasps, held = grasps + len(old["sim_success"]), held + sum(1 for s in old["sim_success"] if s)
            worst = [max(x, y) for x, y in zip(worst, w)]
        row(case, grasps, cpu_old, cpu_new, held, differ, worst, a.cores)
        total = [total[0] + grasps, total[1] + cpu_old, total[2] + cpu_new, total[3] + held, total[4] + differ]
    row("all", total[0], total[1], total[2], total[3], total[4], None, a.cores)
    if a.dataset:
        runs = {}
        for which in ("old", "new"):
            with open(a.dataset + "-" + which + "/summary.json") as f:
                runs[which] = (json.load(f)["this_run"]["simulate_cpu_seconds_per_grasp"],
                               dataset_arrays(a.dataset + "-" + which))
        old, new = runs["old"][1], runs["new"][1]
        assert old.keys() == new.keys() and all(old[k]["grasp"] == new[k]["grasp"] for k in old), \
            "the two dataset runs hold different grasps"
        merged = [{k: sum((npy_values(o[k]) for o in side.values()), []) for k in SIM} for side in (old, new)]
        n, w = compare(*merged)
        row("dataset " + os.path.basename(a.dataset) + " (dataset job's CPU)", len(merged[0]["sim_success"]),
            runs["old"][0] * len(merged[0]["sim_success"]), runs["new"][0] * len(merged[0]["sim_success"]),
            sum(1 for s in merged[0]["sim_success"] if s), n, w, a.cores)


if __name__ == "__main__":
    main()
