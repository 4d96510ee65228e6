#!/usr/bin/env python3
"""Grasps on meshes as users have them, with no key beyond the unit scale.

From the mug of tests/test_shapes.h (written by the DecompositionShapes.DISABLED_Write test),
writes three messy files: a textured OBJ in centimetres whose vertices are split along a seam
(every triangle with x > 0 on its own copy of the vertices, with texture indices), a binary PLY in
millimetres with one vertex per triangle corner, and an open "scan" (OBJ, metres) with its bottom
and a few scattered triangles missing. Each is loaded by object.mesh with only "scale" and grasped
(tasks/box_grasp.json, Allegro, four fingers); prints what the loader said and the grasp metrics.

    /usr/bin/python3 tools/bench/messy_mesh_grasps.py [--batch 8] [--build build]
"""
import argparse
import json
import os
import struct
import subprocess
import tempfile


def read_obj(path):
    vertices, faces = [], []
    for line in open(path):
        parts = line.split()
        if parts and parts[0] == "v":
            vertices.append(tuple(float(x) for x in parts[1:4]))
        elif parts and parts[0] == "f":
            faces.append(tuple(int(x) - 1 for x in parts[1:4]))
    return vertices, faces


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--batch", type=int, default=8)
    parser.add_argument("--build", default="build")
    args = parser.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    build = os.path.join(root, args.build)
    out = tempfile.mkdtemp(prefix="dexwrench-messy-")
    env = dict(os.environ, DEXWRENCH_SHAPES_OUT=out)
    subprocess.run([os.path.join(build, "tests", "dexwrench_tests"), "--gtest_also_run_disabled_tests",
                    "--gtest_filter=DecompositionShapes.DISABLED_Write"], check=True, env=env, stdout=subprocess.DEVNULL)
    v, f = read_obj(os.path.join(out, "mug.obj"))

    # Textured OBJ in centimetres, split along a seam.
    with open(os.path.join(out, "mug_textured.obj"), "w") as o:
        o.write("mtllib mug.mtl\n")
        for copy in range(2):
            for p in v:
                o.write("v %.5f %.5f %.5f\n" % tuple(100 * x for x in p))
        o.write("vt 0 0\nvt 1 0\nvt 0 1\nusemtl glaze\n")
        for t in f:
            base = len(v) if sum(v[i][0] for i in t) > 0 else 0
            o.write("f " + " ".join("%d/%d" % (i + base + 1, k + 1) for k, i in enumerate(t)) + "\n")
    # Binary PLY in millimetres, one vertex per corner.
    with open(os.path.join(out, "mug_corners.ply"), "wb") as o:
        o.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                 "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
                 % (3 * len(f), len(f))).encode())
        for t in f:
            for i in t:
                o.write(struct.pack("<3f", *(1000 * x for x in v[i])))
        for k in range(len(f)):
            o.write(struct.pack("<B3i", 3, 3 * k, 3 * k + 1, 3 * k + 2))
    # An open scan: no outer bottom (z = 0), and every 997th triangle missing.
    with open(os.path.join(out, "mug_scan.obj"), "w") as o:
        for p in v:
            o.write("v %.7f %.7f %.7f\n" % p)
        for k, t in enumerate(f):
            if all(abs(v[i][2]) < 1e-9 for i in t) or k % 997 == 500:
                continue
            o.write("f %d %d %d\n" % tuple(i + 1 for i in t))

    print("| file | loader notes | pieces | fingers touching | penetration mean (mm) | epsilon | simulation success |")
    print("|---|---|---|---|---|---|---|")
    for name, scale in [("mug_textured.obj", 0.01), ("mug_corners.ply", 0.001), ("mug_scan.obj", 1.0)]:
        folder = os.path.join(out, "run_" + name.replace(".", "_"))
        block = {"type": "object.mesh", "path": os.path.join(out, name), "scale": scale}
        run = subprocess.run([os.path.join(build, "dexwrench"), "run", os.path.join(root, "tasks/box_grasp.json"),
                              "--set", "object=" + json.dumps(block), "--set", 'evaluator={"type":"evaluator.mujoco"}',
                              "--set", f"batch={args.batch}", "--set", f"output={folder}"], capture_output=True, text=True)
        if run.returncode != 0:
            print(f"| {name} | FAILED: {run.stderr.strip().splitlines()[-1]} | | | | | |")
            continue
        notes = [l.split(": ", 1)[1] for l in run.stderr.splitlines() if l.startswith(os.path.join(out, name))]
        pieces = [l.split(":")[1].split("convex")[0].strip() for l in run.stderr.splitlines() if "convex pieces" in l]
        m = json.load(open(os.path.join(folder, "summary.json")))["metrics"]
        print(f"| {name} (scale {scale}) | {'; '.join(notes)} | {pieces[0] if pieces else '?'} | "
              f"{m['fingers_touching_mean']:.2f}/4 | {m['penetration_mm_mean']:.2f} | {m['epsilon_mean']:.3f} | "
              f"{m['simulation_success']:.0f} % |", flush=True)


if __name__ == "__main__":
    main()
