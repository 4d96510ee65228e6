"""Synthesize grasps from Python, look at them, and plot them (matplotlib, if installed).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/synthesize_grasps.py [--batch 16] [--out grasps.png]

Runs tasks/box_grasp.json (Allegro hand, four fingers, force closure) with fewer poses and
iterations, picks the pose with the largest epsilon, recomputes its grasp wrench space from
the contacts, and draws the hand's collision spheres, the contacts with their normals and
the force part of the GWS boundary.
"""
import argparse
import os
import time

import numpy as np

import dexwrench as dw

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, default=16)
    parser.add_argument("--iterations", type=int, default=200)
    parser.add_argument("--output", default="results/python_example")
    parser.add_argument("--out", default="grasps.png", help="figure file (needs matplotlib)")
    args = parser.parse_args()

    start = time.perf_counter()
    result = dw.run(os.path.join(ROOT, "tasks", "box_grasp.json"),
                    overrides={"batch": args.batch, "optimizer.iterations": args.iterations, "output": args.output})
    print(f"{len(result.poses)} poses in {time.perf_counter() - start:.1f} s -> {result.path}")
    print(f"epsilon: mean {result.epsilon.mean():.4f}, max {result.epsilon.max():.4f}; "
          f"penetration max {1000 * result.penetration_depth.max():.2f} mm")

    best = int(np.argmax(result.epsilon))
    p, n = result.contact_points[best], result.contact_normals[best]
    g = dw.gws(p, n, mu=0.5, samples=20000, delta=0)
    # The run's epsilon counts the fingers within gws.touch_threshold of the surface only; this
    # one takes all m closest points, touching or not.
    print(f"pose {best}: the run's epsilon (touching fingers) {result.epsilon[best]:.4f}; "
          f"epsilon of all {len(p)} closest points, 20000 directions: {g.epsilon:.4f}")

    hand = dw.Hand(os.path.join(ROOT, "hands", "allegro", "allegro.json"))
    fk = hand.forward(result.poses[best])

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (apt-get install python3-matplotlib)")
        return
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    c, r = fk["spheres"], hand.sphere_radii
    ax.scatter(c[:, 0], c[:, 1], c[:, 2], s=4e5 * r ** 2, alpha=0.25, color="tab:blue", label="hand spheres")
    ax.scatter(p[:, 0], p[:, 1], p[:, 2], color="tab:red", s=30, label="contacts")
    ax.quiver(p[:, 0], p[:, 1], p[:, 2], n[:, 0], n[:, 1], n[:, 2], length=0.02, color="tab:red")
    box = np.array(result.summary["settings"]["object"]["size"]) / 2
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * box
    ax.scatter(corners[:, 0], corners[:, 1], corners[:, 2], color="k", s=5, label="box corners")
    ax.set_title(f"pose {best} (epsilon {result.epsilon[best]:.3f})")
    ax.legend(loc="upper left", fontsize=7)
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    f = g.points[:, :3]
    ax2.scatter(f[:, 0], f[:, 1], f[:, 2], s=0.5, alpha=0.3)
    ax2.set_title("GWS boundary, force components (normalized frame)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
