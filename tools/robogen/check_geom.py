#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Self-intersection check of a RoboGen robot at t = 0, from the trace patch's FILE.geom ('B' box lines).

    python3 check_geom.py ROBOT.json GEOM  ->  prints "ok <min separation m>" or "intersect A B <depth m>"
    exit status 0 = ok, 1 = self-intersecting

Mirrors RoboGen's BodyVerifier (src/evolution/engine/BodyVerifier.cpp), which robogen-file-viewer does not
run for .json robots: two bodies of different parts that are not parent and child must not collide.
Boxes only (the 'B' lines give lengths 0 for the cylinders inside ParametricJoint and LightSensor, which
are ignored). Oriented-box separating-axis test; a penetration deeper than --tol (default 1e-4 m) counts.
"""
import argparse
import itertools
import json
import sys


def rot(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def separation(a, b):
    """Largest separation over the 15 SAT axes (negative = overlap depth along the best axis)."""
    (ca, ra, ha), (cb, rb, hb) = a, b
    axa = [[ra[0][i], ra[1][i], ra[2][i]] for i in range(3)]
    axb = [[rb[0][i], rb[1][i], rb[2][i]] for i in range(3)]
    d = [cb[i] - ca[i] for i in range(3)]
    axes = axa + axb
    for u, v in itertools.product(axa, axb):
        c = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        n = (c[0] ** 2 + c[1] ** 2 + c[2] ** 2) ** 0.5
        if n > 1e-6:
            axes.append([x / n for x in c])
    best = -1e9
    for L in axes:
        dot = lambda p, q: p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
        pa = sum(ha[i] * abs(dot(axa[i], L)) for i in range(3))
        pb = sum(hb[i] * abs(dot(axb[i], L)) for i in range(3))
        best = max(best, abs(dot(d, L)) - pa - pb)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("robot")
    ap.add_argument("geom")
    ap.add_argument("--tol", type=float, default=1e-4)
    a = ap.parse_args()
    robot = json.load(open(a.robot))
    adjacent = set()
    for c in robot["body"].get("connection", []):
        adjacent.add((c["src"], c["dest"]))
        adjacent.add((c["dest"], c["src"]))
    boxes = []
    for line in open(a.geom):
        f = line.split()
        if f[0] != "B":
            continue
        lx, ly, lz = map(float, f[10:13])
        if lx <= 0 or ly <= 0 or lz <= 0:
            continue
        boxes.append((f[1], ([float(v) for v in f[3:6]], rot([float(v) for v in f[6:10]]), [lx / 2, ly / 2, lz / 2])))
    worst = None
    min_sep = 1e9
    for (pa, ba), (pb, bb) in itertools.combinations(boxes, 2):
        if pa == pb or (pa, pb) in adjacent:
            continue
        s = separation(ba, bb)
        min_sep = min(min_sep, s)
        if s < -a.tol and (worst is None or s < worst[2]):
            worst = (pa, pb, s)
    if worst:
        print("intersect %s %s %.5f" % (worst[0], worst[1], -worst[2]))
        sys.exit(1)
    print("ok %.5f" % min_sep)


if __name__ == "__main__":
    main()
