#!/usr/bin/env python3
"""MuJoCo penetration and success on non-convex objects, with convex pieces and with the hull.

Writes the test shapes (mug, bowl, torus, L-shape, handle, thin plate, and convex objects of
similar size) as OBJ files, runs tasks/box_grasp.json (Allegro, four-finger precision grasp,
six-force test) on each with evaluator.mujoco, once with the default decomposition and once with
"decomposition": false (the hull), and prints a table: synthesis penetration (the exact mesh) next
to MuJoCo's own at the grasp pose, and simulation success.

    /usr/bin/python3 tools/bench/decomposition_physics.py [--batch 40] [--build build]
        [--objects bowl] [--no-hull] [--decomposition '{"search": 6, "max_pieces": 40}']
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

NON_CONVEX = ["mug", "bowl", "torus", "l_shape", "handle", "thin_plate"]
CONVEX = ["box", "cylinder", "sphere", "flat_box"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--batch", type=int, default=40)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default=None)
    parser.add_argument("--objects", default=None, help="comma-separated subset, e.g. mug,box")
    parser.add_argument("--no-hull", action="store_true", help="only the pieces, not the hull comparison")
    parser.add_argument("--decomposition", default=None,
                        help='keys of the decomposition block, e.g. \'{"search": 6, "max_pieces": 40}\'')
    args = parser.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    build = os.path.join(root, args.build)
    out = args.out or tempfile.mkdtemp(prefix="dexwrench-decomposition-physics-")
    shapes = os.path.join(out, "shapes")
    os.makedirs(shapes, exist_ok=True)
    env = dict(os.environ, DEXWRENCH_SHAPES_OUT=shapes)
    subprocess.run([os.path.join(build, "tests", "dexwrench_tests"), "--gtest_also_run_disabled_tests",
                    "--gtest_filter=DecompositionShapes.DISABLED_Write"], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    print("| object | physics | pieces | synthesis penetration mean / max (mm) | MuJoCo penetration mean / max (mm) "
          "| mean abs difference (mm) | poses within 1 mm | simulation success |")
    print("|---|---|---|---|---|---|---|---|")
    names = args.objects.split(",") if args.objects else NON_CONVEX + CONVEX
    for name in names:
        for mode in (["pieces", "hull"] if name in NON_CONVEX and not args.no_hull else ["pieces"]):
            block = {"type": "object.mesh", "path": os.path.join(shapes, name + ".obj")}
            if mode == "hull":
                block["decomposition"] = False
            elif args.decomposition:
                block["decomposition"] = dict({"type": "decomposition.planes"}, **json.loads(args.decomposition))
            folder = os.path.join(out, f"{name}_{mode}")
            run = subprocess.run([os.path.join(build, "dexwrench"), "run", os.path.join(root, "tasks/box_grasp.json"),
                                  "--set", "object=" + json.dumps(block),
                                  "--set", 'evaluator={"type":"evaluator.mujoco"}',
                                  "--set", f"batch={args.batch}", "--set", f"output={folder}"],
                                 capture_output=True, text=True)
            if run.returncode != 0:
                print(run.stdout, run.stderr, file=sys.stderr)
                sys.exit(1)
            pieces = "hull"
            for line in run.stderr.splitlines():
                if "convex pieces for physics" in line:
                    pieces = line.split(":")[1].split("convex")[0].strip()
            summary = json.load(open(os.path.join(folder, "summary.json")))
            synth = 1e3 * np.load(os.path.join(folder, "penetration_depth.npy"))
            sim = 1e3 * np.load(os.path.join(folder, "sim_penetration.npy"))
            diff = np.abs(sim - synth)
            print(f"| {name} | {mode} | {pieces} | {synth.mean():.2f} / {synth.max():.2f} | {sim.mean():.2f} / {sim.max():.2f} "
                  f"| {diff.mean():.2f} | {100 * np.mean(diff <= 1.0):.0f} % | {summary['metrics']['simulation_success']:.0f} % |",
                  flush=True)


if __name__ == "__main__":
    main()
