#!/usr/bin/env python3
"""Table V over several sessions: the per-object records of shards run on the GPU machine, merged.

A session has 30 minutes of device time and the machine's disk does not outlive it, while the
whole table (5,000 objects x 20 grasps) needs about 45 minutes there. So the table is made shard by
shard (`TABLE5_SHARD=I/N bash tools/device/gpu_dataset.sh table5`, which brings back the shard's
manifest.json and summary) and the records are kept here, one line an object:

  python3 tools/bench/table5_merge.py [--folder DIR] add MANIFEST.json SUMMARY.json [MANIFEST SUMMARY ...]
  python3 tools/bench/table5_merge.py [--folder DIR] report

`add` appends the objects to objects.csv of DIR (default docs/results/table5_gpu/) (an object already there must have
the same record: a shard run twice gives the same grasps) and the run to runs.csv; `report` prints
SS, MP and epsilon over the objects so far beside the paper's figures, the device time they took,
and which objects are still missing. Shards of different N may be mixed (0/8, then 2/16 and
10/16 ...) as long as they do not overlap; an overlap with a different record is an error.
"""
import argparse
import csv
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OBJECTS, RUNS = "objects.csv", "runs.csv"  # in the folder
SET_SIZE = 5000
OBJECT_FIELDS = ["index", "object", "seed", "grasps", "held", "penetration_mm_sum", "penetration_mm_max",
                 "epsilon_sum", "epsilon_positive", "failures"]
RUN_FIELDS = ["shard", "objects", "grasps", "wall_seconds", "grasps_per_second", "simulate_cpu_seconds_per_grasp",
              "optimize_seconds", "threads", "device", "ss_percent"]


def read(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write(path, fields, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    temporary = path + ".tmp"
    with open(temporary, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    os.replace(temporary, path)  # never a half-written table


def object_row(r, where):
    if not r.get("simulated"):
        sys.exit("%s: object %s was not simulated (an evaluator=null run?)" % (where, r.get("index")))
    failures = ";".join("%s:%d" % kv for kv in sorted(r.get("failures", {}).items()))
    return {"index": str(r["index"]), "object": r["object"], "seed": str(r["seed"]), "grasps": str(r["grasps"]),
            "held": str(r["held"]), "penetration_mm_sum": repr(r["penetration_mm_sum"]),
            "penetration_mm_max": repr(r["penetration_mm_max"]), "epsilon_sum": repr(r["epsilon_sum"]),
            "epsilon_positive": str(r["epsilon_positive"]), "failures": failures}


def add(folder, paths):
    if len(paths) % 2:
        sys.exit("add: expected pairs MANIFEST.json SUMMARY.json")
    objects = {row["index"]: row for row in read(os.path.join(folder, OBJECTS))}
    runs = read(os.path.join(folder, RUNS))
    for manifest_path, summary_path in zip(paths[0::2], paths[1::2]):
        manifest = json.load(open(manifest_path))
        summary = json.load(open(summary_path))
        if manifest.get("name") != "table5" or summary.get("name") != "table5":
            sys.exit("%s, %s: expected the manifest and summary of tasks/paper/table5.json" % (manifest_path, summary_path))
        run = summary["this_run"]
        if any(r["shard"] == run["shard"] for r in runs):
            print("%s: shard %s is kept already; skipped" % (summary_path, run["shard"]))
            continue
        if run["grasps"] != summary["grasps"]:
            sys.exit("%s: this run made %d of the folder's %d grasps (a resumed folder: add the run that finished it "
                     "with the totals of all its runs by hand)" % (summary_path, run["grasps"], summary["grasps"]))
        for r in manifest["objects"]:
            row = object_row(r, manifest_path)
            old = objects.get(row["index"])
            if old is not None and old != row:
                sys.exit("%s: object %s differs from the record already kept" % (manifest_path, row["index"]))
            objects[row["index"]] = row
        p = run["processes"][0]
        runs.append({"shard": run["shard"], "objects": summary["objects"], "grasps": run["grasps"],
                     "wall_seconds": "%.1f" % run["wall_seconds"], "grasps_per_second": "%.1f" % run["grasps_per_second"],
                     "simulate_cpu_seconds_per_grasp": "%.3f" % run["simulate_cpu_seconds_per_grasp"],
                     "optimize_seconds": "%.1f" % p["optimize_seconds"], "threads": p["threads"], "device": p["device"],
                     "ss_percent": "%.2f" % summary["ss_percent"]})
    write(os.path.join(folder, OBJECTS), OBJECT_FIELDS, sorted(objects.values(), key=lambda row: int(row["index"])))
    write(os.path.join(folder, RUNS), RUN_FIELDS, runs)
    report(folder)


def report(folder):
    objects = read(os.path.join(folder, OBJECTS))
    runs = read(os.path.join(folder, RUNS))
    if not objects:
        sys.exit("no objects yet in %s (run `add` first)" % os.path.join(folder, OBJECTS))
    grasps = sum(int(o["grasps"]) for o in objects)
    held = sum(int(o["held"]) for o in objects)
    penetration = sum(float(o["penetration_mm_sum"]) for o in objects)
    epsilon = sum(float(o["epsilon_sum"]) for o in objects)
    wall = sum(float(r["wall_seconds"]) for r in runs)
    failures = {}
    for o in objects:
        for item in filter(None, o["failures"].split(";")):
            key, _, n = item.rpartition(":")
            failures[key] = failures.get(key, 0) + int(n)
    done = {int(o["index"]) for o in objects}
    missing = SET_SIZE - len(done)
    print("Table V on the GPU machine, %d of %d objects (%.1f %%), shards %s" % (
        len(done), SET_SIZE, 100.0 * len(done) / SET_SIZE, ", ".join(r["shard"] for r in runs)))
    print("| method | grasps | objects | SS (%) | MP (mm) | eps | valid | time |")
    print("|---|---|---|---|---|---|---|---|")
    print("| ours (shards so far) | %d | %d | %.1f | %.2f | %.3f | %d | %.0f s of device wall time (%.1f grasps/s); "
          "the whole set at that rate: %.0f min |" % (
              grasps, len(done), 100.0 * held / grasps, penetration / grasps, epsilon / grasps, held, wall,
              grasps / wall, SET_SIZE * grasps / len(done) / (grasps / wall) / 60.0))
    print("| Ours (paper) | 100000 | 5000 | 42.5 | 4.8 | 0.50 | | 1.2 h (GPU) |")
    print("| DexGraspNet (paper) | 100000 | 5000 | 37.0 | 7.9 | 0.67 | | 60 h (GPU) |")
    print("failures: " + ", ".join("%s %d" % kv for kv in sorted(failures.items(), key=lambda kv: -kv[1])))
    if missing:
        print("missing: %d objects (first: %s)" % (missing, ", ".join(
            str(i) for i in [i for i in range(SET_SIZE) if i not in done][:8])))
        print("shards that make exactly them: " + " ".join(shards_of(set(range(SET_SIZE)) - done)))


def shards_of(missing):
    """The fewest shards I/N, N = 8, 16, 32, ... (coarsest first), whose objects are all missing
    and which together make every missing object."""
    shards, n = [], 8
    while missing:
        for i in range(n):
            part = set(range(i, SET_SIZE, n))
            if part and part <= missing:
                shards.append("%d/%d" % (i, n))
                missing -= part
        if n >= SET_SIZE:
            shards += ["%d/%d" % (i, SET_SIZE) for i in sorted(missing)]
            break
        n *= 2
    return shards


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--folder", default=os.path.join(ROOT, "docs", "results", "table5_gpu"))
    parser.add_argument("command", choices=["add", "report"])
    parser.add_argument("files", nargs="*", help="add: MANIFEST.json SUMMARY.json pairs")
    args = parser.parse_args()
    if args.command == "add":
        add(args.folder, args.files)
    elif args.files:
        parser.error("report takes no files")
    else:
        report(args.folder)


if __name__ == "__main__":
    main()
