#!/usr/bin/env python3
"""Would ending a holding load early, once the object has come to rest, change any verdict?

Reads the output of dexwrench_load_replay (every load run its full 500 steps, the object's pose
every 10 steps) and tries rules of the form: from step START, at each 50-step check, stop the load
as held if the object's pose change over the last WINDOW steps, extrapolated xK to step 500, keeps
it under FRAC of the limits (5 cm, 15 deg). A load "wrong" is one the rule stops that fails at a
later check (the evaluator's checks: every 50 steps); a verdict flips when a grasp that fails
becomes held. Also prints the verdicts (the evaluator's checks) to compare with sim_success.npy.

  build/dexwrench mjcf RUN --pose I --out sceneI.xml   (for each pose)
  build/dexwrench_load_replay scene*.xml > replay.txt
  python3 tools/bench/rest_rule.py replay.txt
"""
import math
import sys

LT, LR = 0.05, math.radians(15)


def parse(path):
    scenes = []
    for line in open(path):
        w = line.split()
        if w[0] == "scene":
            scenes.append({"name": w[1], "loads": []})
        elif w[0] == "load":
            v = list(map(float, w[2:-2]))
            scenes[-1]["loads"].append([v[i:i + 7] for i in range(0, len(v), 7)])
    return [s for s in scenes if len(s["loads"]) == 6 and all(len(p) == 50 for p in s["loads"])]


def motion(p):
    n = math.sqrt(sum(x * x for x in p[3:]))
    return math.sqrt(p[0] ** 2 + p[1] ** 2 + p[2] ** 2), 2 * math.acos(min(1.0, abs(p[3]) / n))


def between(a, b):
    na, nb = math.sqrt(sum(x * x for x in a[3:])), math.sqrt(sum(x * x for x in b[3:]))
    dot = abs(sum(a[3 + i] * b[3 + i] for i in range(4))) / (na * nb)
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3))), 2 * math.acos(min(1.0, dot))


def fails_at(poses):
    """The first 50-step check that finds the object past a limit, or 0."""
    for s in range(50, 501, 50):
        t, r = motion(poses[s // 10 - 1])
        if t > LT or r > LR:
            return s
    return 0


def stops_at(poses, start, window, k, frac):
    for s in range(max(start, window), 500, 50):
        t, r = motion(poses[s // 10 - 1])
        dt, dr = between(poses[s // 10 - 1], poses[(s - window) // 10 - 1])
        rest = (500 - s) / window
        if t + k * dt * rest <= frac * LT and r + k * dr * rest <= frac * LR:
            return s
    return 0


def main():
    scenes = parse(sys.argv[1])
    held = [0 if any(fails_at(p) for p in s["loads"]) else 1 for s in scenes]
    print("%d scenes, %d held (the evaluator's checks); verdicts: %s" % (len(scenes), sum(held),
                                                                       "".join(map(str, held))))
    for start, window, k, frac in [(50, 50, 2, 0.5), (100, 50, 1, 1), (100, 50, 2, 0.5), (100, 50, 4, 0.5),
                                   (100, 100, 2, 0.5), (150, 50, 2, 0.5), (200, 100, 2, 0.5)]:
        wrong, flips, steps_old, steps_new, examples = 0, 0, 0, 0, []
        for s in scenes:
            failed_old = failed_new = False
            for i, poses in enumerate(s["loads"]):
                f, st = fails_at(poses), stops_at(poses, start, window, k, frac)
                hidden = bool(st and f and st < f)
                if hidden:
                    wrong += 1
                    examples.append("%s load %d: stopped at %d, fails at %d" % (s["name"], i, st, f))
                if not failed_old:
                    steps_old += f or 500
                    failed_old = bool(f)
                if not failed_new:
                    steps_new += st if (st and (not f or hidden)) else (f or 500)
                    failed_new = bool(f) and not hidden
            flips += failed_old != failed_new
        n = len(scenes)
        print("start %d, window %d, x%g, %g of the limits: %d loads stopped early that fail later, %d verdicts "
              "flipped; steps a grasp %.0f -> %.0f (%.2fx)" % (start, window, k, frac, wrong, flips,
                                                             200 + steps_old / n, 200 + steps_new / n,
                                                             (200 + steps_old / n) / (200 + steps_new / n)))
        for e in examples[:3]:
            print("    " + e)


if __name__ == "__main__":
    main()
