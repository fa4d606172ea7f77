#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Compares ReCoLab against RoboGen on recorded robots (tests/data/robogen/<name>/, written by
tools/robogen-record.sh): geometry at t = 0, 8 s core displacement, racing fitness and per-joint RMS.

usage: compare.py [--cli build/app/recolab-cli] [--engine recolab|bullet] [--iterations N] [--ir-hits H] [--data DIR] [--json OUT] [NAME ...]
Prints one row per robot and the correlations over the robots that move at least 5 cm in RoboGen.
"""
import argparse, csv, json, math, os, subprocess, sys, tempfile

def read_geom(path):
    parts, joints = {}, {}
    for line in open(path):
        t = line.split()
        if not t:
            continue
        if t[0] == 'P':
            parts[t[1]] = [float(v) for v in t[2:5]]
        elif t[0] == 'J':
            joints[t[2]] = (int(t[1]), [float(v) for v in t[3:6]], [float(v) for v in t[6:9]])
    return parts, joints

def read_trace(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith('#')]
    return rows[0], [[float(v) for v in r] for r in rows[1:]]

def spearman(a, b):
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(order):
            j = i
            while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2.0
            i = j + 1
        return r
    ra, rb = ranks(a), ranks(b)
    return pearson(ra, rb)

def pearson(a, b):
    n = len(a)
    ma, mb = sum(a) / n, sum(b) / n
    sa = math.sqrt(sum((x - ma) ** 2 for x in a))
    sb = math.sqrt(sum((y - mb) ** 2 for y in b))
    return sum((x - ma) * (y - mb) for x, y in zip(a, b)) / (sa * sb) if sa > 0 and sb > 0 else float('nan')

def compare(cli, engine, data, name, tmp, iterations=None, solver=None, ir_hits=None):
    d = os.path.join(data, name)
    geom, traj = os.path.join(tmp, name + '.geom'), os.path.join(tmp, name + '.csv')
    out = subprocess.run([cli, 'simulate', os.path.join(d, 'robot.json'), '--arena', os.path.join(data, 'flat-arena.json'),
                          '--engine', engine, '--geometry', geom, '--trajectory', traj, '--json']
                         + (['--iterations', str(iterations)] if iterations else [])
                         + (['--joint-solver', solver] if solver else [])
                         + (['--ir-hits', ir_hits] if ir_hits else []),
                         capture_output=True, text=True)
    if out.returncode != 0:
        return {'name': name, 'error': out.stderr.strip().splitlines()[-1] if out.stderr.strip() else 'failed'}
    res = json.loads(out.stdout)
    rgP, rgJ = read_geom(os.path.join(d, 'geom.txt'))
    rlP, rlJ = read_geom(geom)
    root = max(math.dist(rgP[k], rlP[k]) for k in rgP)
    axis = 0.0
    for k, (_, _, ua) in rgJ.items():
        ub = rlJ[k][2]
        c = min(1.0, abs(sum(x * y for x, y in zip(ua, ub))))
        axis = max(axis, math.degrees(math.acos(c)))
    hg, g = read_trace(os.path.join(d, 'trace.csv'))
    hl, l = read_trace(traj)
    rg_motor = {m: part for part, (m, _, _) in rgJ.items()}
    rl_col = {part: hl.index('a%d' % m) for part, (m, _, _) in rlJ.items()}
    # RoboGen row j (j >= 1) is physics step 8j + 1, ReCoLab's sample j is the same step after the hold step.
    n = min(len(g) - 1, len(l))
    rms = {}
    for m, part in rg_motor.items():
        cg, cl = hg.index('a%d' % m), rl_col[part]
        # Differences wrapped to [-pi, pi): a wheel's angle wraps round (RoboGen's too).
        se = sum(math.remainder(g[j + 1][cg] - l[j][cl], 2 * math.pi) ** 2 for j in range(n))
        rms[part] = math.degrees(math.sqrt(se / n)) if n else 0.0
    disp_rg = math.hypot(g[-1][1] - g[0][1], g[-1][2] - g[0][2])
    disp_rl = math.hypot(l[-1][1] - res['start']['x'], l[-1][2] - res['start']['y'])
    fit_rg = float(open(os.path.join(d, 'fitness.txt')).read().split()[-1])
    return {'name': name, 'root_mm': root * 1000, 'axis_deg': axis, 'disp_rg': disp_rg, 'disp_rl': disp_rl,
            'racing_rg': fit_rg, 'racing_rl': res['racing'], 'rms_max': max(rms.values()) if rms else 0.0,
            'rms': rms, 'valid': res['valid']}

def robust_names(data):
    """The robots RoboGen reproduces within +-25 % from every perturbed start of DATA/sensitivity.csv (README.md
    there), or None without that file."""
    path = os.path.join(data, 'sensitivity.csv')
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {r['name'] for r in rows
            if all(abs(float(v) / float(r['displacement']) - 1) <= 0.25 for k, v in r.items()
                   if k not in ('name', 'displacement'))}

def main():
    ap = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument('--iterations', type=int, default=None, help='solver iterations per step (default: the simulator\'s)')
    ap.add_argument('--joint-solver', default=None, help='the recolab engine\'s solver (default: the simulator\'s)')
    ap.add_argument('--ir-hits', default=None, help='what an IR sensor reads of several hits: nearest or robogen (default: the simulator\'s)')
    ap.add_argument('--cli', default=os.path.join(here, '..', '..', 'build', 'app', 'recolab-cli'))
    ap.add_argument('--engine', default='recolab')
    ap.add_argument('--data', default=os.path.join(here, '..', '..', 'tests', 'data', 'robogen'))
    ap.add_argument('--json')
    ap.add_argument('names', nargs='*')
    a = ap.parse_args()
    names = a.names or sorted(n for n in os.listdir(a.data) if os.path.isfile(os.path.join(a.data, n, 'robot.json')))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        print('%-22s %7s %7s %8s %8s %6s %8s %8s %7s' % ('robot', 'root', 'axis', 'disp RG', 'disp RL', 'ratio',
                                                      'race RG', 'race RL', 'RMSmax'))
        print('%-22s %7s %7s %8s %8s %6s %8s %8s %7s' % ('', 'mm', 'deg', 'm', 'm', '', 'm', 'm', 'deg'))
        for name in names:
            r = compare(a.cli, a.engine, a.data, name, tmp, a.iterations, a.joint_solver, a.ir_hits)
            rows.append(r)
            if 'error' in r:
                print('%-22s error: %s' % (name, r['error']))
                continue
            ratio = r['disp_rl'] / r['disp_rg'] if r['disp_rg'] > 0 else float('nan')
            print('%-22s %7.3f %7.3f %8.3f %8.3f %6.2f %8.3f %8.3f %7.2f' % (
                name, r['root_mm'], r['axis_deg'], r['disp_rg'], r['disp_rl'], ratio, r['racing_rg'],
                r['racing_rl'], r['rms_max']))
    ok = [r for r in rows if 'error' not in r]
    moving = [r for r in ok if r['disp_rg'] >= 0.05]
    if len(moving) >= 3:
        within = sum(1 for r in moving if abs(r['disp_rl'] / r['disp_rg'] - 1) <= 0.25)
        print('\nrobots: %d compared, %d moving >= 5 cm in RoboGen; within +-25 %%: %d of %d' % (
            len(ok), len(moving), within, len(moving)))
        print('displacement: Spearman %.3f, Pearson %.3f (moving robots)' % (
            spearman([r['disp_rg'] for r in moving], [r['disp_rl'] for r in moving]),
            pearson([r['disp_rg'] for r in moving], [r['disp_rl'] for r in moving])))
        logs = sorted(abs(math.log(max(r['disp_rl'], 1e-6) / r['disp_rg'])) for r in moving)
        print('displacement ratio: median |log(ReCoLab/RoboGen)| %.3f (a factor of %.2f)' % (
            logs[len(logs) // 2], math.exp(logs[len(logs) // 2])))
        print('racing fitness: Spearman %.3f (moving robots)' % spearman([r['racing_rg'] for r in moving],
                                                                        [r['racing_rl'] for r in moving]))
        print('geometry: max root difference %.3f mm, max hinge axis difference %.3f deg (all robots)' % (
            max(r['root_mm'] for r in ok), max(r['axis_deg'] for r in ok)))
        robust = robust_names(a.data)
        rm = [r for r in moving if r['name'] in robust] if robust is not None else []
        if len(rm) >= 3:
            outside = ['%s %.2f' % (r['name'], r['disp_rl'] / r['disp_rg']) for r in rm
                       if abs(r['disp_rl'] / r['disp_rg'] - 1) > 0.25]
            print('robust (RoboGen within +-25 %% of itself from every start of sensitivity.csv): %d of %d within '
                  '+-25 %%, Spearman %.3f%s' % (len(rm) - len(outside), len(rm),
                                               spearman([r['disp_rg'] for r in rm], [r['disp_rl'] for r in rm]),
                                               '; outside: ' + ', '.join(outside) if outside else ''))
    if a.json:
        json.dump(rows, open(a.json, 'w'), indent=1)

if __name__ == '__main__':
    sys.exit(main())
