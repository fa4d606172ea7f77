#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""RoboGen against itself: how far a robot's 8 s core displacement moves when RoboGen's own start is perturbed
by an amount that is physically nothing (a turn of the start azimuth by a thousandth to a tenth of a degree, a
shift of the start by 1 um to 0.1 mm). This is the sensitivity of each robot's motion to rounding, the floor under
any comparison of a second simulator with RoboGen: a robot that RoboGen itself does not reproduce within +-25 %
under such a perturbation cannot be expected to within +-25 % in another engine.

Needs the patched RoboGen build (/work/shared/robogen/build-robogen.sh) and the recorded reference set
(tests/data/robogen/). Not run by CI. Prints a table and the same statistics tools/robogen/compare.py prints.

usage: sensitivity.py [--robogen DIR] [--conf conf8.txt] [--azimuth DEG] [--shift M] [--json OUT] [NAME ...]
       sensitivity.py --csv tests/data/robogen/sensitivity.csv   # the recorded file: every perturbation of
                                                                # PERTURBATIONS, per moving robot
"""
import argparse, csv, json, math, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from compare import spearman, pearson  # noqa: E402


def displacement(trace):
    with open(trace) as f:
        f.readline()
        rows = [l for l in f if l.strip() and not l.startswith('#')]
    a = [float(v) for v in rows[0].split(',')[1:3]]
    b = [float(v) for v in rows[-1].split(',')[1:3]]
    return math.hypot(b[0] - a[0], b[1] - a[1])


def run(viewer, conf, robot, work, x, y, azimuth):
    start = os.path.join(work, 'start.txt')
    with open(start, 'w') as f:
        f.write('%.9f %.9f %.9f\n' % (x, y, azimuth))
    c = os.path.join(work, 'conf.txt')
    with open(conf) as src, open(c, 'w') as dst:
        dst.write(src.read().rstrip('\n') + '\nstartPositionConfigFile=' + start + '\n')
    trace = os.path.join(work, 'trace.csv')
    env = dict(os.environ, RG_TRACE=trace)
    p = subprocess.run([viewer, robot, c, '--no-visualization'], cwd=work, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    if p.returncode != 0 or not os.path.exists(trace):
        return None
    return displacement(trace)


# The perturbations of the recorded file, in its column order: (column, x shift m, y shift m, azimuth deg).
# RoboGen's start file takes an azimuth in [0, 360): 359.99 is a turn by -0.01 degrees.
PERTURBATIONS = [
    ('azimuth_0.01deg', 0.0, 0.0, 0.01),
    ('shift_0.1mm', 0.0001, 0.0, 0.0),
    ('azimuth_0.001deg', 0.0, 0.0, 0.001),
    ('azimuth_-0.001deg', 0.0, 0.0, 359.999),
    ('azimuth_-0.01deg', 0.0, 0.0, 359.99),
    ('azimuth_0.1deg', 0.0, 0.0, 0.1),
    ('shift_x_1um', 0.000001, 0.0, 0.0),
    ('shift_y_1um', 0.0, 0.000001, 0.0),
    ('shift_x_-0.1mm', -0.0001, 0.0, 0.0),
    ('shift_y_0.1mm', 0.0, 0.0001, 0.0),
    ('shift_y_-0.1mm', 0.0, -0.0001, 0.0),
    ('shift_xy_10um', 0.00001, 0.00001, 0.0),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--robogen', default=os.path.expanduser(os.environ.get('ROBOGEN_DIR', '~/.cache/robogen')))
    ap.add_argument('--conf', default='/work/shared/robogen/conf8.txt')
    ap.add_argument('--data', default=os.path.join(HERE, '..', '..', 'tests', 'data', 'robogen'))
    ap.add_argument('--azimuth', type=float, default=0.01)
    ap.add_argument('--shift', type=float, default=0.0)
    ap.add_argument('--json')
    ap.add_argument('--csv', help='run both standard perturbations and write name,displacement,azimuth_0.01deg,'
                    'shift_0.1mm for every moving robot')
    ap.add_argument('names', nargs='*')
    a = ap.parse_args()
    viewer = os.path.join(a.robogen, 'build', 'robogen-file-viewer')
    with open(os.path.join(a.data, 'index.csv')) as f:
        index = list(csv.DictReader(f))
    names = a.names or [r['name'] for r in index if r['moves'] == '1']
    base = {r['name']: float(r['displacement']) for r in index}
    if a.csv:
        with tempfile.TemporaryDirectory() as tmp, open(a.csv, 'w') as f:
            f.write('name,displacement,' + ','.join(p[0] for p in PERTURBATIONS) + '\n')
            for n in names:
                robot = os.path.join(a.data, n, 'robot.json')
                ds = [run(viewer, a.conf, robot, tmp, x, y, az) for _, x, y, az in PERTURBATIONS]
                if any(d is None for d in ds):
                    print('%-24s failed' % n)
                    continue
                f.write('%s,%.6f,' % (n, base[n]) + ','.join('%.6f' % d for d in ds) + '\n')
                ratios = [d / base[n] for d in ds]
                print('%-24s %8.3f  ratios %.2f-%.2f%s' % (n, base[n], min(ratios), max(ratios),
                      '' if all(0.75 <= r <= 1.25 for r in ratios) else '  (chaotic)'), flush=True)
        return
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in names:
            d = run(viewer, a.conf, os.path.join(a.data, n, 'robot.json'), tmp, a.shift, 0.0, a.azimuth)
            if d is None:
                print('%-24s failed' % n)
                continue
            out.append({'name': n, 'robogen': base[n], 'perturbed': d, 'ratio': d / base[n] if base[n] else None})
            print('%-24s %8.3f %8.3f %6.2f' % (n, base[n], d, d / base[n] if base[n] else float('nan')), flush=True)
    xs = [r['robogen'] for r in out]
    ys = [r['perturbed'] for r in out]
    within = sum(1 for r in out if r['ratio'] is not None and 0.75 <= r['ratio'] <= 1.25)
    print('\nperturbation: azimuth %g deg, shift %g m' % (a.azimuth, a.shift))
    print('robots: %d; within +-25 %% of RoboGen unperturbed: %d of %d' % (len(out), within, len(out)))
    print('displacement: Spearman %.3f, Pearson %.3f' % (spearman(xs, ys), pearson(xs, ys)))
    if a.json:
        with open(a.json, 'w') as f:
            json.dump({'azimuth': a.azimuth, 'shift': a.shift, 'robots': out, 'within': within,
                       'spearman': spearman(xs, ys), 'pearson': pearson(xs, ys)}, f, indent=1)


if __name__ == '__main__':
    main()
