#!/usr/bin/env python3
"""CPU time of evaluating one pose in MuJoCo (issue target: at most 50 ms), one thread.

Synthesizes 100 poses of a force-closure task (six tests per pose: the worst case) and of a
one-load task, then re-evaluates each run folder with `dexwrench eval --set evaluator.threads=1`
and divides the process's CPU time (user + system, from the OS) by the number of poses.

  python3 tools/bench/evaluation_time.py [--out results/bench_eval] [--repeats 3]
"""
import argparse
import json
import os
import resource
import subprocess

from run_utils import CLI, run

parser = argparse.ArgumentParser()
parser.add_argument("--out", default="results/bench_eval")
parser.add_argument("--repeats", type=int, default=3)
args = parser.parse_args()

print("Medians of %d runs. 'evaluator': the evaluator's own time on one thread; 'process': CPU time of the"
      " whole `dexwrench eval` process (start-up and rebuilding the job's geometry included)." % args.repeats)
print("| task | tests per pose | steps per test | poses | evaluator ms per pose | process CPU ms per pose | SS (%) |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for task, tests in (("tasks/table3/lid.json", 6), ("tasks/table3/knob2.json", 1)):
    out = os.path.join(args.out, os.path.basename(task)[:-5])
    summary, _ = run(task, out=out)
    per_pose, own = [], []
    for _ in range(args.repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([CLI, "eval", out, "-q", "--set", "evaluator.threads=1"], check=True, capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        per_pose.append(1e3 * cpu / summary["batch"])
        with open(os.path.join(out, "summary.json")) as f:
            evaluated = json.load(f)
        own.append(evaluated["evaluation"]["per_pose_ms"])
    per_pose.sort()
    own.sort()
    steps = summary["settings"]["evaluator"].get("steps", 200)
    ss = evaluated["metrics"]["simulation_success"]
    print("| %s | %d | %d | %d | %.1f | %.1f | %.0f |" % (task, tests, steps, summary["batch"], own[len(own) // 2],
                                                      per_pose[len(per_pose) // 2], ss))
