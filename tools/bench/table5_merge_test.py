#!/usr/bin/env python3
"""ctest table5_merge: table5_merge.py keeps shards' records and sums them (no numpy needed).

Two made-up shards of three objects each: the report's totals are the records' sums, adding a
shard again changes nothing, a record that differs from the kept one is refused, and an odd file
list is refused; every refusal leaves the kept files as they were.
"""
import json
import os
import subprocess
import sys
import tempfile

TOOL = os.path.join(os.path.dirname(os.path.abspath(__file__)), "table5_merge.py")


def shard(folder, name, indices, held, shard_text):
    objects = [{"index": i, "object": "box_%04d" % i, "seed": 1000 + i, "grasps": 20, "held": h, "simulated": True,
                "penetration_mm_sum": 2.0 * i, "penetration_mm_max": 0.5, "epsilon_sum": 18.0, "epsilon_positive": 20,
                "failures": {"grip": 20 - h} if h < 20 else {}} for i, h in zip(indices, held)]
    grasps = 20 * len(indices)
    summary = {"name": "table5", "objects": len(indices), "grasps": grasps, "ss_percent": 100.0 * sum(held) / grasps,
               "this_run": {"shard": shard_text, "grasps": grasps, "wall_seconds": 10.0, "grasps_per_second": grasps / 10.0,
                            "simulate_cpu_seconds_per_grasp": 0.4,
                            "processes": [{"optimize_seconds": 1.0, "threads": 16, "device": "test"}]}}
    paths = [os.path.join(folder, name + ".manifest.json"), os.path.join(folder, name + ".summary.json")]
    json.dump({"name": "table5", "objects": objects}, open(paths[0], "w"))
    json.dump(summary, open(paths[1], "w"))
    return paths


def run(folder, *args):
    done = subprocess.run([sys.executable, TOOL, "--folder", folder] + list(args), capture_output=True, text=True)
    return done.returncode, done.stdout + done.stderr


def main():
    failures = []

    def check(condition, what):
        if not condition:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        kept = os.path.join(tmp, "kept")
        a = shard(tmp, "a", [0, 2, 4], [20, 10, 15], "0/2")
        b = shard(tmp, "b", [1, 3, 5], [5, 20, 20], "1/2")
        code, out = run(kept, "add", *a, *b)
        check(code == 0, "add two shards: exit %d\n%s" % (code, out))
        # 120 grasps, 90 held (75 %), penetration (0+2+4+6+8+10) * 2 = 30 mm over 120 grasps, eps 0.9.
        check("| ours (shards so far) | 120 | 6 | 75.0 | 0.25 | 0.900 | 90 | 20 s" in out, "totals:\n" + out)
        check("grip 30" in out, "failures summed:\n" + out)
        check("missing: 4994 objects (first: 6, 7," in out, "missing objects:\n" + out)
        # objects 0-5 made: every 8th from 6 and 7, then the 16ths and 32nds around 0-5 (made by no 8th).
        check("shards that make exactly them: 6/8 7/8 " in out, "shards for the missing objects:\n" + out)
        before = open(os.path.join(kept, "objects.csv")).read(), open(os.path.join(kept, "runs.csv")).read()
        code, out = run(kept, "add", *a)
        check(code == 0 and "kept already; skipped" in out, "the same shard again: exit %d\n%s" % (code, out))
        check("| 120 | 6 |" in out, "the same shard again must not count twice:\n" + out)
        c = shard(tmp, "c", [4, 6], [14, 20], "0/3")  # object 4 now holds 14 grasps, not 15
        code, out = run(kept, "add", *c)
        check(code != 0 and "object 4 differs" in out, "a differing record: exit %d\n%s" % (code, out))
        code, out = run(kept, "add", a[0])
        check(code != 0 and "expected pairs" in out, "an odd file list: exit %d\n%s" % (code, out))
        after = open(os.path.join(kept, "objects.csv")).read(), open(os.path.join(kept, "runs.csv")).read()
        check(before == after, "a refused or repeated add changed the kept files")
        code, out = run(os.path.join(tmp, "empty"), "report")
        check(code != 0 and "no objects yet" in out, "report of nothing: exit %d\n%s" % (code, out))
    for f in failures:
        print("FAILED: " + f)
    print("table5_merge: %d checks failed" % len(failures) if failures else "table5_merge: all checks passed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
