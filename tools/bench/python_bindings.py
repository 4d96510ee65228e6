#!/usr/bin/env python3
"""Issue 17's targets, measured side by side in one run (rounds interleaved, medians):

  1. gws from Python at K = 1e6, m = 5 (numpy in, numpy out) against the C++ call
     (dexwrench_bench_gws: estimate_gws, directions sampled once, outside the timing; the
     Python call reuses its cached directions the same way).
  2. A 100-pose synthesis run from Python (dexwrench.run, arrays loaded) against the CLI
     (dexwrench run, a fresh process: plugin loading included, as a user would run it).
  3. A second Python thread keeps running while a long gws call works (its ticks per second
     during the call against an idle second).

  PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_bindings.py [--build build] [--rounds 5]
"""
import argparse
import json
import os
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

if not args.skip_run:
    print("\n## 2. %s, %d poses, from Python against the CLI (wall time of the whole run)" % (args.pipeline, args.batch))
    cli_s, py_s = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.rounds):
            start = time.perf_counter()
            subprocess.run([cli, "run", args.pipeline, "--quiet", "--set", "batch=%d" % args.batch,
                            "--set", "output=" + os.path.join(tmp, "cli")], check=True, capture_output=True)
            cli_s.append(time.perf_counter() - start)
            start = time.perf_counter()
            result = dw.run(args.pipeline, overrides={"batch": args.batch, "output": os.path.join(tmp, "py")})
            py_s.append(time.perf_counter() - start)
            assert result.poses.shape[0] == args.batch
            print("round %d: CLI %.3f s, Python %.3f s, Python / CLI %.3f" % (r, cli_s[-1], py_s[-1], py_s[-1] / cli_s[-1]))
    print("median: CLI %.3f s, Python %.3f s, Python / CLI = %.3f (target <= 1.05)" %
          (statistics.median(cli_s), statistics.median(py_s), statistics.median(py_s) / statistics.median(cli_s)))

print("\n## 3. A second Python thread during a long call (gws, K = 5e6)")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python", "tests"))
from ticker import Ticker  # noqa: E402

p, n = contacts(3)
with Ticker() as ticker:
    time.sleep(1.0)
    idle_rate = ticker.between(0, time.perf_counter()) / 1.0
    start = time.perf_counter()
    dw.gws(p, n, mu=0.5, samples=5_000_000, delta=15, seed=99)
    end = time.perf_counter()
during = ticker.between(start, end)
print("call %.2f s; the other thread ticked %.0f /s during it, %.0f /s idle (%.0f %%)" %
      (end - start, during / (end - start), idle_rate, 100 * during / (end - start) / idle_rate))
sys.stdout.flush()
