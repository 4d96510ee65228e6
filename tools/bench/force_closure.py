"""Force-closure grasps under the community protocol, per hand: the box, the cylinder and
procedural objects (tasks/box_grasp.json, tasks/cylinder_grasp.json), each evaluated by
evaluator.mujoco and, for the first poses of each run, re-read by dexwrench_mjcf_check from
the exported scenes. Prints a markdown table.

  python3 tools/bench/force_closure.py [--poses 100] [--objects 10] [--object-poses 100]
                                       [--check 10] [--hands allegro,leap,shadow] [--out DIR] [--reuse]
"""
import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import CLI, ROOT, read_npy, run  # noqa: E402

CHECK = os.path.join(os.path.dirname(CLI), "dexwrench_mjcf_check")


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def independent(run_dir, poses, scratch):
    """How many of the first `poses` exported scenes dexwrench_mjcf_check holds."""
    files = []
    for i in range(poses):
        f = os.path.join(scratch, "pose%d.xml" % i)
        subprocess.run([CLI, "mjcf", run_dir, "--pose", str(i), "--out", f], check=True, capture_output=True)
        files.append(f)
    out = subprocess.run([CHECK] + files, capture_output=True, text=True).stdout
    return sum(" held " in line for line in out.splitlines()), len(files)


def one_run(hand, pipeline, sets, out, check, reuse):
    several = any(s.startswith("object_count=") for s in sets)
    wall = float("nan")
    if not (reuse and os.path.exists(os.path.join(out, "objects.json" if several else "summary.json"))):
        _, wall = run(pipeline, "hand.path=hands/%s/%s.json" % (hand, hand), *sets, out=out,
                      summary="objects.json" if several else "summary.json")
    dirs = [out]
    if os.path.exists(os.path.join(out, "objects.json")):
        with open(os.path.join(out, "objects.json")) as f:
            dirs = [os.path.join(out, o["folder"]) for o in json.load(f)["objects"]]
    success, sim_depth, depth, held, checked = [], [], [], 0, 0
    for d in dirs:
        success += read_npy(os.path.join(d, "sim_success.npy"))
        sim_depth += read_npy(os.path.join(d, "sim_penetration.npy"))
        depth += read_npy(os.path.join(d, "penetration_depth.npy"))
        if check > 0:
            h, c = independent(d, min(check, len(read_npy(os.path.join(d, "sim_success.npy")))), out)
            held, checked = held + h, checked + c
    return {"ss": 100 * mean(success), "mp_sim_mm": 1e3 * mean(sim_depth), "mp_mm": 1e3 * mean(depth),
            "poses": len(success), "check": (held, checked), "wall": wall}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=100)
    ap.add_argument("--objects", type=int, default=10)
    ap.add_argument("--object-poses", type=int, default=100)
    ap.add_argument("--check", type=int, default=10, help="poses per object re-read by dexwrench_mjcf_check")
    ap.add_argument("--hands", default="allegro,leap,shadow")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "bench_force_closure"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--reuse", action="store_true", help="keep the run folders already in --out")
    a = ap.parse_args()
    cases = [("box", "tasks/box_grasp.json", ["batch=%d" % a.poses]),
             ("cylinder", "tasks/cylinder_grasp.json", ["batch=%d" % a.poses])]
    if a.objects > 0:
        cases.append(("procedural x%d" % a.objects, "tasks/box_grasp.json",
                      ["batch=%d" % a.object_poses, 'object={"type":"object.procedural","count":%d}' % a.objects,
                       "object_count=0"]))
    jobs = [(h, c) for h in a.hands.split(",") for c in cases]
    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda hc: one_run(hc[0], hc[1][1], hc[1][2],
                                                   os.path.join(a.out, hc[0], hc[1][0].split()[0]), a.check,
                                                   a.reuse), jobs))
    print("| hand | objects | poses | SS (%) | MP in MuJoCo (mm) | MP, synthesis (mm) | dexwrench_mjcf_check held | s |")
    print("|---|---|---|---|---|---|---|---|")
    for (hand, case), r in zip(jobs, results):
        print("| %s | %s | %d | %.1f | %.2f | %.2f | %d of %d | %.0f |" % (
            hand, case[0], r["poses"], r["ss"], r["mp_sim_mm"], r["mp_mm"], r["check"][0], r["check"][1], r["wall"]))


if __name__ == "__main__":
    main()
