"""Table V's rows (issue 16, docs/tables.md "Table V"): ours, DexGraspNet, BODex and the two
ablations as dataset pipelines on the same objects, hand (Shadow) and evaluator (community
protocol), run one after another; prints one markdown table with the paper's figures beside.

  OMP_NUM_THREADS=1 nice -n 5 /usr/bin/python3 tools/bench/table5_rows.py [--size quick|medium]
      [--rows ours,dgn,dgn_greedy,bodex,ours_anneal] [--out results/table5_rows] [--set KEY=VALUE ...]

--set goes to every row (e.g. --set backend=cuda on the GPU machine: the rows then run on the GPU
where their parts have CUDA twins; the backend column says where each ran). A row written ROW@BACKEND
(e.g. bodex@cpu) runs with that backend whatever --set says, so one run can time a method on both.
Each row keeps its pipeline's objects_per_batch: on the GPU every row, DexGraspNet's too, runs that
many objects in one launch (tools/device/gpu_dataset.sh rows). Synthesis s per valid
grasp: the synthesis' wall time (summary.json this_run, every process) over the valid grasps, the
issue's "time per valid grasp on the same GPU in one run" when the rows run on one GPU.

Each row is `dexwrench dataset PIPELINE --set size=SIZE --set resume=false --set output=OUT/SIZE/ROW`
(started over). CPU s per valid grasp: the synthesis' CPU time (its
threads', summary.json `synthesis_cpu_seconds`) over the grasps that held in simulation.
"""
import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import CLI, ROOT  # noqa: E402

ROWS = {
    "ours": ("ours: task energy + greedy_gd (500 it.)", "tasks/paper/table5.json"),
    "dgn": ("DexGraspNet: its energy + annealing (6000 it.)", "tasks/baselines/table5_dexgraspnet.json"),
    "dgn_greedy": ("DexGraspNet energy + our greedy_gd (500 it.)", "tasks/baselines/table5_dexgraspnet_greedy.json"),
    "bodex": ("BODex: its QP energy + its optimizer (500 it.)", "tasks/baselines/table5_bodex.json"),
    "ours_anneal": ("ours energy + annealing (6000 it.)", "tasks/baselines/table5_ours_annealing.json"),
}


def cell(x, fmt):
    return "-" if x is None else fmt % x


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--size", default="quick")
    parser.add_argument("--rows", default=",".join(ROWS))
    parser.add_argument("--out", default=os.path.join(ROOT, "results", "table5_rows"))
    parser.add_argument("--set", action="append", default=[], help="KEY=VALUE for every row")
    args = parser.parse_args()
    entries = args.rows.split(",")
    for entry in entries:
        if entry.partition("@")[0] not in ROWS:
            parser.error("--rows: unknown row '%s' (rows: %s; ROW@BACKEND picks a backend)" % (entry, ", ".join(ROWS)))
    # eps: the paper's estimate (the smallest sampled |w|); eps (Eq. 3): by the support function, where
    # the rows ran with --set gws.epsilon_support=true (docs/gws.md, "Metrics").
    print("| method | backend | grasps | objects | SS % | MP mm | eps | eps (Eq. 3) | valid | synthesis CPU s | CPU s per valid grasp | synthesis s per valid grasp | wall s | load average (start, end) | failures |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    paper = []
    failed = []
    for entry in entries:
        key, _, backend = entry.partition("@")
        label, pipeline = ROWS[key]
        load0 = os.getloadavg()[0]
        start = time.time()
        out = os.path.join(args.out, args.size, entry.replace("@", "_"))
        cmd = [CLI, "dataset", os.path.join(ROOT, pipeline), "--set", "size=" + args.size, "--set", "resume=false",
               "--set", "output=" + out]
        for extra in args.set:
            cmd += ["--set", extra]
        if backend:
            cmd += ["--set", "backend=" + backend]
        done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        wall = time.time() - start
        if done.returncode != 0:
            # One failing row must not cost the others (a device call has minutes): say why, go on.
            failed.append(entry)
            print("| %s | failed (exit %d) | | | | | | | | | | | %.0f | | %s |" % (
                label, done.returncode, wall, (done.stderr.strip().splitlines() or ["?"])[-1].replace("|", "/")),
                flush=True)
            continue
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        paper = s.get("paper", paper)
        fails = ", ".join("%s %d" % kv for kv in sorted(s["failures"].items(), key=lambda kv: -kv[1]))
        processes = s.get("this_run", {}).get("processes", [])
        devices = sorted({p.get("device", "?") for p in processes})
        synthesis_wall = sum(p.get("synthesis_seconds", 0.0) for p in processes)
        per_valid = synthesis_wall / s["valid_grasps"] if s["valid_grasps"] else None
        print("| %s | %s | %d | %d | %s | %s | %s | %s | %d | %.1f | %s | %s | %.0f | %.1f, %.1f | %s |" % (
            label, ", ".join(devices), s["grasps"], s["objects"], cell(s["ss_percent"], "%.1f"),
            cell(s["mp_mm"], "%.2f"), cell(s["epsilon_mean"], "%.3f"), cell(s.get("epsilon_support_mean"), "%.3f"),
            s["valid_grasps"], s["synthesis_cpu_seconds"],
            cell(s["synthesis_cpu_seconds_per_valid_grasp"], "%.2f"), cell(per_valid, "%.3f"), wall, load0,
            os.getloadavg()[0], fails), flush=True)
    for row in paper:
        print("| %s (paper) | | %d | %d | %.1f | %.1f | %.2f | | | | | | %s | | |" % (
            row["method"], row["grasps"], row["objects"], row["ss"], row["mp_mm"], row["epsilon"], row["time"]))
    if failed:
        sys.exit("rows failed: " + ", ".join(failed))


if __name__ == "__main__":
    main()
