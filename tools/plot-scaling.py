#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Draws `recolab-cli bench scaling --json` as a figure: physics cost per step against the robot's size, with
and without collisions between the robot's own parts, and a straight line through the origin fitted to the
self-colliding case (what "cost grows linearly with parts" would look like).

usage: recolab-cli bench scaling --json > scaling.json
       python3 tools/plot-scaling.py scaling.json docs/scaling.svg   # needs matplotlib (python3-matplotlib)
"""
import json
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src, out = sys.argv[1], sys.argv[2]
    doc = json.load(open(src))
    rows = doc['results']
    parts = [r['parts'] for r in rows]
    with_self = [1e6 / r['stepsPerSecond'] for r in rows]
    without = [1e6 / r['stepsPerSecondNoSelfCollision'] for r in rows]
    slope = sum(p * c for p, c in zip(parts, with_self)) / sum(p * p for p in parts)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(parts, with_self, 'o-', label='parts collide with each other (default)')
    ax.plot(parts, without, 's--', label='no self-collision')
    ax.plot([0, max(parts)], [0, slope * max(parts)], ':', color='grey',
            label='linear fit through 0: %.2f µs per part' % slope)
    ax.set_xlabel('parts')
    ax.set_ylabel('CPU µs per physics step')
    ax.set_title('ReCoLab %s engine, physics revision %d, %g s per robot' %
                 (doc['engine'], doc.get('physicsRevision', 0), doc['seconds']))
    ax.grid(True, alpha=0.3)
    ax.legend(loc='upper left', fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    print('wrote', out)


if __name__ == '__main__':
    main()
