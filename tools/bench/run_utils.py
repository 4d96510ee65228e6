"""Small helpers for the benchmark scripts: run the CLI, read a run folder (no numpy needed)."""
import json
import os
import struct
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.environ.get("DEXWRENCH_CLI", os.path.join(ROOT, "build", "dexwrench"))


def run(pipeline, *sets, out, summary="summary.json"):
    """Runs `dexwrench run PIPELINE --set ...`; returns (the run's summary, wall seconds)."""
    args = [CLI, "run", os.path.join(ROOT, pipeline), "-q", "--set", "output=" + out]
    for s in sets:
        args += ["--set", s]
    start = time.time()
    done = subprocess.run(args, capture_output=True, text=True)
    wall = time.time() - start
    if done.returncode != 0:
        raise RuntimeError(" ".join(args) + "\n" + done.stdout + done.stderr)
    with open(os.path.join(out, summary)) as f:
        return json.load(f), wall


def read_npy(path):
    """A float64 or float32 .npy file as a flat list."""
    with open(path, "rb") as f:
        data = f.read()
    header_len = struct.unpack("<H", data[8:10])[0]
    header = data[10:10 + header_len].decode()
    body = data[10 + header_len:]
    fmt, size = ("d", 8) if "<f8" in header else ("f", 4)
    return list(struct.unpack("<%d%s" % (len(body) // size, fmt), body))
