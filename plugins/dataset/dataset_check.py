#!/usr/bin/env python3
"""Checks of `dexwrench dataset` that need whole processes (ctest and tools/bench/dataset_kills.sh).

  dataset_check.py kills --kills N [--objects K] [--seed S]   kill -9 at random moments, resume, compare
  dataset_check.py mpi --mpirun MPIRUN [--ranks R]            mpirun -np R gives the grasps of one process
  dataset_check.py shards                                     --shard 0/2 + 1/2 give the grasps of one process
  (--backend cuda: the same on the GPU; several ranks then share it)

Each mode first makes a reference dataset with one uninterrupted process, then the dataset the
mode's way, and compares them object by object (every array of every .npz). It prints a line of
figures and exits non-zero on any lost, duplicated, half-written or differing object.
Needs Debian's python3-numpy (run with /usr/bin/python3).
"""
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("DEXWRENCH_CLI", os.path.join(ROOT, "build", "dexwrench"))


def pipeline(folder, objects, backend="cpu"):
    """A tiny force-closure dataset: Allegro, procedural objects, short optimization and simulation."""
    path = os.path.join(folder, "tiny.json")
    with open(path, "w") as f:
        json.dump({
            "extends": os.path.join(ROOT, "tasks", "box_grasp.json"),
            "type": "job.dataset",
            "name": "tiny",
            "object": {"type": "object.procedural", "count": objects, "seed": 3, "min_size": 0.05,
                       "max_size": 0.1, "shape": None, "size": None, "name": None},
            "batch": 2,
            "objects_per_batch": 2,
            "threads": 2,
            "backend": backend,
            "optimizer": {"iterations": 15},
            "gws": {"metric_samples": 500},
            "evaluator": {"type": "evaluator.mujoco", "steps": 30, "phase_steps": 10},
            "sizes": None,
        }, f)
    return path


def run(args, **kwargs):
    done = subprocess.run(args, capture_output=True, text=True, **kwargs)
    if done.returncode != 0:
        sys.exit("FAILED: " + " ".join(args) + "\n" + done.stdout + done.stderr)
    return done


def dataset(path, out, *extra, launcher=()):
    return run(list(launcher) + [CLI, "dataset", path, "-q", "--set", "output=" + out] + list(extra))


def check_folder(out, expect_all=None):
    """Every object file whole and named for its index, once; returns {index: file}. No other
    files in objects/ than whole .npz and temporaries of write_file_atomic."""
    objects = os.path.join(out, "objects")
    found = {}
    problems = []
    if not os.path.isdir(objects):
        return found, problems
    for name in sorted(os.listdir(objects)):
        path = os.path.join(objects, name)
        if ".tmp." in name:
            continue  # a temporary of a killed writer: never read, removed by the next run
        if not name.endswith(".npz"):
            problems.append("unexpected file " + name)
            continue
        try:
            with zipfile.ZipFile(path) as z:
                bad = z.testzip()
                if bad:
                    problems.append(name + ": damaged member " + bad)
                record = json.loads(z.read("record.json"))
            data = np.load(path)
            grasps = data["grasp"]
            if grasps.shape[0] != record["grasps"]:
                problems.append(name + ": %d grasps, record says %d" % (grasps.shape[0], record["grasps"]))
        except Exception as e:  # a half-written file would land here
            problems.append(name + ": unreadable: " + repr(e))
            continue
        index = record["index"]
        if not name.startswith("%06d_" % index):
            problems.append(name + ": holds object %d" % index)
        if index in found:
            problems.append("object %d twice: %s and %s" % (index, found[index], name))
        found[index] = name
    if expect_all is not None:
        manifest = json.load(open(os.path.join(out, "manifest.json")))
        listed = [r["index"] for r in manifest["objects"]]
        if len(listed) != len(set(listed)):
            problems.append("manifest lists an object twice")
        if sorted(listed) != sorted(found):
            problems.append("manifest and objects/ differ")
    return found, problems


def compare(ref, out, objects):
    """Lost, duplicated and differing objects of `out` against `ref`."""
    found, problems = check_folder(out, expect_all=True)
    lost = [i for i in range(objects) if i not in found]
    differing = []
    for index, name in found.items():
        a, b = np.load(os.path.join(ref, "objects", name)), np.load(os.path.join(out, "objects", name))
        for key in a.files:
            if key == "record.json":
                continue
            if key not in b.files or not np.array_equal(a[key], b[key]):
                differing.append("%s: %s" % (name, key))
                break
    return lost, problems, differing


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mode", choices=["kills", "mpi", "shards"])
    parser.add_argument("--kills", type=int, default=4)
    parser.add_argument("--objects", type=int, default=6)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--mpirun", default="mpirun")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--backend", default="cpu", help="cpu (the reference) or cuda")
    parser.add_argument("--keep", help="keep the datasets in this folder")
    options = parser.parse_args()
    folder = options.keep or tempfile.mkdtemp(prefix="dw_dataset_")
    os.makedirs(folder, exist_ok=True)
    path = pipeline(folder, options.objects, options.backend)
    ref, out = os.path.join(folder, "reference"), os.path.join(folder, options.mode)
    shutil.rmtree(ref, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    start = time.time()
    dataset(path, ref)
    reference_seconds = time.time() - start
    report = {"mode": options.mode, "objects": options.objects, "reference_seconds": round(reference_seconds, 2)}
    failed = False

    if options.mode == "kills":
        rng = random.Random(options.seed)
        kills = 0
        midway = []  # problems seen right after a kill
        finished_at = []
        while kills < options.kills:
            proc = subprocess.Popen([CLI, "dataset", path, "-q", "--set", "output=" + out],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            delay = rng.uniform(0.05, 1.1 * reference_seconds)
            try:
                proc.wait(timeout=delay)
                finished_at.append(kills)  # finished before the kill: nothing to kill this round
                err = proc.stderr.read().decode()
                if proc.returncode != 0:
                    sys.exit("FAILED: the resumed run exited %d:\n%s" % (proc.returncode, err))
                shutil.rmtree(out)  # start over, so that every round kills something
                continue
            except subprocess.TimeoutExpired:
                pass
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait()
            kills += 1
            found, problems = check_folder(out)
            midway += ["after kill %d at %.2f s: %s" % (kills, delay, p) for p in problems]
        dataset(path, out)  # the same command finishes the dataset
        lost, problems, differing = compare(ref, out, options.objects)
        problems = midway + problems
        report.update({"kills": kills, "lost": len(lost), "duplicated_or_damaged": len(problems),
                       "differing": len(differing), "restarts_without_kill": len(finished_at)})
    elif options.mode == "mpi":
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_rmaps_base_oversubscribe="1",
                   # containers often forbid the cross-process memory copies of the shared-memory transport
                   OMPI_MCA_btl_vader_single_copy_mechanism="none")
        start = time.time()
        done = run([options.mpirun, "--oversubscribe", "-np", str(options.ranks), CLI, "dataset", path, "-q",
                    "--set", "output=" + out, "--set", "threads=1"], env=env)
        report["mpi_seconds"] = round(time.time() - start, 2)
        lost, problems, differing = compare(ref, out, options.objects)
        summary = json.load(open(os.path.join(out, "summary.json")))
        ranks = {p["rank"] for p in summary["this_run"]["processes"]}
        by_rank = {}
        for r in json.load(open(os.path.join(out, "manifest.json")))["objects"]:
            by_rank[r["rank"]] = by_rank.get(r["rank"], 0) + 1
        report.update({"ranks_in_summary": len(ranks), "objects_by_rank": by_rank, "lost": len(lost),
                       "duplicated_or_damaged": len(problems), "differing": len(differing)})
        if len(ranks) != options.ranks or not summary["complete"]:
            problems.append("the summary does not merge %d ranks: %s" % (options.ranks, sorted(ranks)))
    else:
        for i in range(2):
            dataset(path, out, "--shard", "%d/2" % i)
        lost, problems, differing = compare(ref, out, options.objects)
        summary = json.load(open(os.path.join(out, "summary.json")))
        report.update({"lost": len(lost), "duplicated_or_damaged": len(problems), "differing": len(differing),
                       "complete": summary["complete"]})
        if not summary["complete"]:
            problems.append("summary.json after both shards is not complete")

    for p in problems + ["differs from the one-process reference: " + d for d in differing] + \
            ["lost: object %d" % i for i in lost]:
        print("  " + p)
        failed = True
    print(json.dumps(report))
    if not options.keep:
        shutil.rmtree(folder, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
