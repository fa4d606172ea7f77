#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Draws the learning-rate sweep of docs/learning.md ("Why the reward barely moves, and where learning
helps"): the reward per 10 s episode against the episode, one panel per robot, one curve per alpha, each
curve a 10-episode running mean over the raw rewards (faint). The reward of a robot that never moves (its
distance to the goal at the start x 250 control steps) is drawn as a dotted line.

usage: /usr/bin/python3 tools/plot-learning-alpha.py DIR docs/learning-alpha   # writes .svg and .png
  DIR holds curve-ROBOT-ALPHA.csv files written by `recolab-cli learn ... --csv` (episode,reward), for
  the robots and alphas listed below (see docs/learning.md for the commands).
Needs matplotlib (Debian's python3-matplotlib: run with /usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use('Agg')
matplotlib.rcParams['svg.hashsalt'] = 'recolab'
import matplotlib.pyplot as plt  # noqa: E402

ROBOTS = [('star-ffn1', 'walking starfish body, random FFN brain (moves 15 cm / 10 s)'),
          ('r11', 'random robot, seed 11 (moves 1.0 cm / 10 s)'),
          ('r12', 'random robot, seed 12 (moves 1.3 cm / 10 s)')]
ALPHAS = ['0', '1', '0.1', '0.01', '0.001', '0.0001']
COLOURS = {'0': 'black', '1': 'tab:purple', '0.1': 'tab:blue', '0.01': 'tab:orange', '0.001': 'tab:green',
           '0.0001': 'tab:red'}
STILL = 250 * (1.4 ** 2 + 1.4 ** 2) ** 0.5  # 250 steps at 1.98 m from goal B


def read(path):
    with open(path) as f:
        return [float(row['reward']) for row in csv.DictReader(f)]


def running_mean(v, n=10):
    out, s = [], 0.0
    for i, x in enumerate(v):
        s += x
        if i >= n:
            s -= v[i - n]
        out.append(s / min(i + 1, n))
    return out


def main():
    src, stem = sys.argv[1], sys.argv[2]
    robots = [r for r in ROBOTS if os.path.exists(os.path.join(src, 'curve-%s-0.01.csv' % r[0]))]
    fig, axes = plt.subplots(len(robots), 1, figsize=(7.0, 2.9 * len(robots)), squeeze=False)
    for ax, (robot, title) in zip(axes[:, 0], robots):
        for a in ALPHAS:
            path = os.path.join(src, 'curve-%s-%s.csv' % (robot, a))
            if not os.path.exists(path):
                continue
            r = read(path)
            ep = list(range(1, len(r) + 1))
            label = 'no learning (alpha 0)' if a == '0' else 'alpha %s' % a
            ax.plot(ep, r, color=COLOURS[a], alpha=0.15, linewidth=0.6)
            ax.plot(ep, running_mean(r), color=COLOURS[a], linewidth=1.3, label=label)
        ax.axhline(-STILL, color='grey', linestyle=':', linewidth=1.0, label='standing still at the start')
        ax.set_title(title, fontsize=9)
        ax.set_ylabel('reward per episode')
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel('episode (10 s each; curves: 10-episode running mean, raw faint)')
    axes[0, 0].legend(loc='lower left', fontsize=7, ncol=3)
    fig.suptitle('OLPOMDP, Euclidean reward (Eq. 5.23), beta 0.95, goal (1.4, -1.4), seed 1', fontsize=10)
    fig.tight_layout()
    for ext in ('svg', 'png'):
        out = '%s.%s' % (stem, ext)
        fig.savefig(out, metadata={'Date': None} if ext == 'svg' else {'Software': None}, dpi=110)
        print('wrote', out)


if __name__ == '__main__':
    main()
