#!/usr/bin/env python3
"""Issue 17's targets, measured side by side in one run (rounds interleaved, medians):

  1. gws from Python at K = 1e6, m = 5 (numpy in, numpy out) against the C++ call
     (dexwrench_bench_gws: estimate_gws, directions sampled once, outside the timing; the
     Python call reuses its cached directions the same way).
  2. A 100-pose synthesis run from Python (a fresh python3 that imports dexwrench and calls
     dexwrench.run, arrays loaded) against the CLI (dexwrench run, a fresh process), in
     alternating order; each run's own synthesis time is reported beside.
  3. A second Python thread keeps running while a long gws call works (its ticks per second
     during the call against an idle second).

  PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_bindings.py [--build build] [--rounds 5]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import dexwrench as dw

parser = argparse.ArgumentParser()
parser.add_argument("--build", default="build")
parser.add_argument("--rounds", type=int, default=5)
parser.add_argument("--gws-repeats", type=int, default=20)
parser.add_argument("--pipeline", default="tasks/box_grasp.json")
parser.add_argument("--batch", type=int, default=100)
parser.add_argument("--skip-run", action="store_true")
parser.add_argument("--skip-gws", action="store_true")
args = parser.parse_args()
cli = os.path.join(args.build, "dexwrench")
bench = os.path.join(args.build, "dexwrench_bench_gws")
K, m = 1_000_000, 5


def contacts(seed):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(m, 3))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    return 0.05 * x, -x


def python_gws_ms(repeats):
    p, n = contacts(12)
    keep = dw.directions(K, 0)  # sampled once, like the C++ benchmark  # noqa: F841
    dw.gws(p, n, mu=0.5, samples=K, delta=15)  # warm
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        g = dw.gws(p, n, mu=0.5, samples=K, delta=15)
        times.append(1e3 * (time.perf_counter() - start))
        assert g.points.shape == (K, 6)
    return statistics.median(times)


def cpp_gws_ms(repeats):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        subprocess.run([bench, "--m", str(m), "--K", str(K), "--repeats", str(repeats), "--baseline-cases", "0",
                        "--json", out], check=True, capture_output=True)
        with open(out) as f:
            return json.load(f)["rows"][0]["cpu_ms"]


print("# dexwrench Python bindings benchmark (%s; %d CPU threads visible; %s)" %
      (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), os.cpu_count(), dw.cuda_device()))
print("\n## 1. gws, K = 1e6, m = 5, PCF, delta = 15 deg, CPU (median of %d calls per round)" % args.gws_repeats)
cpp, py = [], []
for r in range(0 if args.skip_gws else args.rounds):
    cpp.append(cpp_gws_ms(args.gws_repeats))
    py.append(python_gws_ms(args.gws_repeats))
    print("round %d: C++ %.2f ms, Python %.2f ms, Python / C++ %.3f" % (r, cpp[-1], py[-1], py[-1] / cpp[-1]))
if cpp:
    ratio = statistics.median(py) / statistics.median(cpp)
    print("median: C++ %.2f ms, Python %.2f ms, Python / C++ = %.3f (target <= 1.10)" %
          (statistics.median(cpp), statistics.median(py), ratio))

PY_RUN = """
import sys, dexwrench as dw
r = dw.run(sys.argv[1], overrides={"batch": int(sys.argv[2]), "output": sys.argv[3]})
assert r.poses.shape[0] == int(sys.argv[2])
"""


def timed(command):
    """Wall time and CPU time (user + system, from the child's rusage) of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def synthesis_seconds(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)["timing"]["synthesis_seconds"]


if not args.skip_run:
    # Both sides are fresh processes (the Python one imports dexwrench, loads the plugins, runs
    # and loads the arrays), in alternating order; synthesis_seconds (from each run's
    # summary.json) is the same C++ loop on both sides, so the rest is what the front end costs.
    print("\n## 2. %s, %d poses, from Python against the CLI (wall time of the whole run, fresh processes)" %
          (args.pipeline, args.batch))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            cli_out, py_out = os.path.join(tmp, "cli%d" % r), os.path.join(tmp, "py%d" % r)
            run_cli = [cli, "run", args.pipeline, "--quiet", "--set", "batch=%d" % args.batch, "--set", "output=" + cli_out]
            run_py = [sys.executable, "-c", PY_RUN, args.pipeline, str(args.batch), py_out]
            if r % 2 == 0:
                c, p_ = timed(run_cli), timed(run_py)
            else:
                p_, c = timed(run_py), timed(run_cli)
            row = {"cli": c[0], "py": p_[0], "cli_cpu": c[1], "py_cpu": p_[1],
                   "cli_syn": synthesis_seconds(cli_out), "py_syn": synthesis_seconds(py_out)}
            rows.append(row)
            print("round %d (%s first): wall CLI %.2f s, Python %.2f s (%.3f); CPU time CLI %.2f s, Python %.2f s "
                  "(%.3f); synthesis CLI %.2f s, Python %.2f s" %
                  (r, "CLI" if r % 2 == 0 else "Python", row["cli"], row["py"], row["py"] / row["cli"], row["cli_cpu"],
                   row["py_cpu"], row["py_cpu"] / row["cli_cpu"], row["cli_syn"], row["py_syn"]))
    med = {k: statistics.median(x[k] for x in rows) for k in rows[0]}
    print("median: wall CLI %.2f s, Python %.2f s, Python / CLI = %.3f; CPU time CLI %.2f s, Python %.2f s, "
          "Python / CLI = %.3f (target <= 1.05)" % (med["cli"], med["py"], med["py"] / med["cli"], med["cli_cpu"],
                                                     med["py_cpu"], med["py_cpu"] / med["cli_cpu"]))

print("\n## 3. A second Python thread during a long call (gws, K = 5e6)")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "tests"))
from ticker import tick_rates  # noqa: E402

p, n = contacts(3)
idle_rate, rate, seconds = tick_rates(lambda: dw.gws(p, n, mu=0.5, samples=5_000_000, delta=15, seed=99), 1.0)
print("call %.2f s; the other thread ticked %.0f /s during it, %.0f /s idle (%.0f %%)" %
      (seconds, rate, idle_rate, 100 * rate / idle_rate))
sys.stdout.flush()
