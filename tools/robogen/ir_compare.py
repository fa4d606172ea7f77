#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Compares ReCoLab's IR sensor readings with RoboGen's recorded ones (tests/data/robogen/*/trace.csv).

For every recorded robot with IR sensors, runs `recolab-cli simulate` in the flat arena (optionally with
--ir-hits) and counts, per sensor, the control steps at which ReCoLab's reading differs from RoboGen's by
more than 0.01, in the first 0.5 s (13 readings, while the two runs' poses still agree) and over the 8 s.
RoboGen's trace lists the inputs in its robot file's neuron order, ReCoLab's in body::ioLayout order (the
core's 6 IMU channels, then every sensor part in pre-order, children by slot); the sensor's part id maps one
to the other. Needs a built recolab-cli; not RoboGen.

usage: ir_compare.py [--cli build/app/recolab-cli] [--data tests/data/robogen] [--ir-hits nearest|robogen]
"""
import argparse, csv, json, os, subprocess, sys, tempfile

SENSORS = ('light_sensor', 'ir_sensor')


def preorder(node, out):
    out.append((node['id'], node['type']))
    for child in sorted(node.get('children', []), key=lambda c: c.get('slot', 0)):
        preorder(child, out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--cli', default=os.path.join(root, 'build', 'app', 'recolab-cli'))
    ap.add_argument('--data', default=os.path.join(root, 'tests', 'data', 'robogen'))
    ap.add_argument('--ir-hits', default=None)
    a = ap.parse_args()
    early_bad = early_all = late_bad = late_all = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name in sorted(os.listdir(a.data)):
            d = os.path.join(a.data, name)
            robot_file, trace_file = os.path.join(d, 'robot.json'), os.path.join(d, 'trace.csv')
            if not (os.path.isfile(robot_file) and os.path.isfile(trace_file)):
                continue
            robot = json.load(open(robot_file))
            types = {p['id']: p['type'] for p in robot['body']['part']}
            inputs = [n for n in robot['brain']['neuron'] if n['layer'] == 'input']
            irs = [i for i, n in enumerate(inputs) if types[n['bodyPartId']] == 'IrSensor']
            if not irs:
                continue
            converted = os.path.join(tmp, name + '.json')
            subprocess.run([a.cli, 'convert', robot_file, '-o', converted], check=True, capture_output=True)
            parts = []
            preorder(json.load(open(converted))['body'], parts)
            column = {pid: 6 + k for k, pid in enumerate(pid for pid, t in parts if t in SENSORS)}
            trajectory = os.path.join(tmp, name + '.csv')
            subprocess.run([a.cli, 'simulate', robot_file, '--arena', os.path.join(a.data, 'flat-arena.json'),
                            '--trajectory', trajectory] + (['--ir-hits', a.ir_hits] if a.ir_hits else []),
                           check=True, capture_output=True)
            rg = list(csv.DictReader(open(trace_file)))
            rl = list(csv.DictReader(open(trajectory)))
            n = min(len(rg), len(rl))
            cells = []
            for i in irs:
                pid = inputs[i]['bodyPartId']
                j = column[pid]
                bad = [abs(float(rg[k]['in%d' % i]) - float(rl[k]['in%d' % j])) > 0.01 for k in range(n)]
                early, late = sum(bad[:13]), sum(bad)
                early_bad += early; early_all += min(13, n); late_bad += late; late_all += n
                cells.append('%s %d/%d' % (pid, early, late))
            print('%-20s %s' % (name, '  '.join(cells)))
    print('readings differing by more than 0.01: first 0.5 s %d of %d; 8 s %d of %d'
          % (early_bad, early_all, late_bad, late_all))


if __name__ == '__main__':
    sys.exit(main())
