#!/usr/bin/env python3
"""How close two estimates of Eq. 3's epsilon come to it: the paper's (the smallest sampled |w_k|,
`epsilon` of `dexwrench gws`) and ours by the support function (`epsilon_support`).

The reference shares no code with dexwrench: numpy evaluates the PCF support function
h(u) = sum_i max(0, n_i.z + mu |z - (n_i.z) n_i|), z = u_f + u_tau x p_i (exact cones of height 1,
the normalized contacts of `dexwrench gws`), over --reference random directions, and walks the best
40 downhill on the sphere (random candidates, shrinking steps). Eq. 3's epsilon is min over the
unit sphere of h (the distance from the origin to the boundary); every value of h is an upper
bound of it, so the reference is one too, and an estimate above the reference is above epsilon by
at least as much.

  /usr/bin/python3 tools/bench/epsilon_accuracy.py [--cases 16] [--reference 1000000] [--seed 3]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_utils import CLI  # noqa: E402


def support(P, N, mu, U):
    total = np.zeros(len(U))
    for p, n in zip(P, N):
        z = U[:, :3] + np.cross(U[:, 3:], p)
        a = z @ n
        total += np.maximum(0, a + mu * np.linalg.norm(z - a[:, None] * n, axis=1))
    return total


def walk(P, N, mu, u, rng):
    u = u / np.linalg.norm(u)
    best, step = support(P, N, mu, u[None])[0], 0.05
    while step > 1e-8:
        candidates = u + step * rng.standard_normal((64, 6))
        candidates /= np.linalg.norm(candidates, axis=1)[:, None]
        values = support(P, N, mu, candidates)
        i = np.argmin(values)
        if values[i] < best:
            best, u = values[i], candidates[i]
        else:
            step *= 0.7
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=16)
    ap.add_argument("--reference", type=int, default=1000000)
    ap.add_argument("--seed", type=int, default=3)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    Ks = (2000, 20000, 100000)
    excess = {K: ([], []) for K in Ks}
    with tempfile.TemporaryDirectory() as tmp:
        contacts, out = os.path.join(tmp, "c.json"), os.path.join(tmp, "g.json")
        for case in range(a.cases):
            m, mu = int(rng.integers(3, 6)), [0.3, 0.5, 1.0][case % 3]
            d = rng.standard_normal((m, 3))
            d /= np.linalg.norm(d, axis=1)[:, None]
            P, N = 0.04 * d + 0.002 * rng.standard_normal((m, 3)), -d  # around a centre, inward normals
            json.dump({"points": P.tolist(), "normals": N.tolist()}, open(contacts, "w"))
            ours = {}
            for K in Ks:
                subprocess.run([CLI, "gws", "--contacts", contacts, "--mu", str(mu), "--samples", str(K), "--delta", "0",
                                "--out", out], check=True, capture_output=True)
                g = json.load(open(out))
                ours[K] = (g["epsilon"], g["epsilon_support"])
            Pn = (P - np.array(g["center"])) / g["scale"]
            U = rng.standard_normal((a.reference, 6))
            U /= np.linalg.norm(U, axis=1)[:, None]
            values = support(Pn, N, mu, U)
            reference = min(walk(Pn, N, mu, U[i], rng) for i in np.argsort(values)[:40])
            if reference <= 1e-9:
                print("case %d: not force closure (reference %.2g; ours %s)" % (
                    case, reference, ", ".join("%.2g" % ours[K][1] for K in Ks)))
                continue
            for K in Ks:
                excess[K][0].append(ours[K][0] / reference - 1)
                excess[K][1].append(ours[K][1] / reference - 1)
            print("case %d: m = %d, mu = %.1f, epsilon %.5f; excess of the paper's estimate %s; of ours %s" % (
                case, m, mu, reference, " ".join("%+.3f" % (ours[K][0] / reference - 1) for K in Ks),
                " ".join("%+.1e" % (ours[K][1] / reference - 1) for K in Ks)), flush=True)
    print("| K | smallest |w_k| (the paper's estimate): median / largest excess over epsilon | "
          "epsilon by the support function: mean / largest excess |")
    print("| --- | --- | --- |")
    for K in Ks:
        paper, mine = np.array(excess[K][0]), np.array(excess[K][1])
        print("| %d | %+.0f %% / %+.0f %% | %+.3f %% / %+.3f %% |" % (
            K, 100 * np.median(paper), 100 * paper.max(), 100 * mine.mean(), 100 * mine.max()))


if __name__ == "__main__":
    main()
