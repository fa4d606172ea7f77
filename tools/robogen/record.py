#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Run robots in RoboGen's robogen-file-viewer (trace patch) and store reference data. Used by
tools/robogen-record.sh (read its header first); python3, standard library only.

    python3 record.py --viewer BIN --conf CONF --out DIR [--reset] ROBOT.json...

For each ROBOT.json (name = file name without .json) writes DIR/<name>/:
  robot.json   the input, byte for byte
  geom.txt     the trace patch's FILE.geom (P/B/J lines at t = 0)
  trace.csv    the trace patch's per-step rows at 25 Hz: physics steps 1, 9, 17, ..., 1601 (the steps at
               which the brain is fed and stepped), columns t,x,y,z,yaw,a*,in* (RoboGen's numbers as
               printed; out* dropped: they follow from robot.json and in*)
  final.txt    the '#F part x y z' lines (every part's root after the last step)
  fitness.txt  RoboGen's printed racing fitness
Skips (and lists in DIR/skipped.txt) robots RoboGen refuses, that stop early, blow up, or self-intersect
at t = 0 (check_geom.py and, with --verifier, verify_body.cpp). Rewrites DIR/index.csv from every DIR/*/ present.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MOVE_THRESHOLD = 0.05      # m of core xy displacement in the 8 s run
SUBSAMPLE = 8              # physics steps per stored row: dt 0.005 s -> 25 Hz


def run_one(viewer, conf, robot, work):
    trace = os.path.join(work, "trace.csv")
    env = dict(os.environ, RG_TRACE=trace)
    for k in ("RG_SLIP", "RG_SOFT_ERP", "RG_SOFT_CFM", "RG_NO_SELF"):
        env.pop(k, None)   # reference data uses RoboGen's default contact model
    p = subprocess.run([viewer, robot, conf, "--no-visualization"], cwd=work, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    out = p.stdout.decode("utf-8", "replace")
    m = re.search(r"Fitness for the current solution: (\S+)", out)
    if p.returncode != 0 or not m or not os.path.exists(trace):
        lines = [l.strip() for l in out.splitlines() if l.strip() and not l.startswith(".")]
        why = "; ".join(l for l in lines if re.search(r"[Cc]annot|[Pp]roblem|greater|differs|[Ee]rror|"
                                                         r"Quit|not|terminate|[Ff]ailed|burnt", l)) \
            or (lines[-1] if lines else "")
        return None, "rejected (rc %d): %s" % (p.returncode, why[:300])
    fitness = m.group(1)
    rows, final = [], []
    with open(trace) as f:
        header = f.readline().rstrip("\n")
        for line in f:
            if line.startswith("#F"):
                final.append(line[1:].strip())
            else:
                rows.append(line.rstrip("\n"))
    info = {"fitness": fitness, "header": header, "rows": rows, "final": final,
            "geom": open(trace + ".geom").read(), "log": out}
    return info, None


def check(info, robot, work, verifier):
    rows = info["rows"]
    if len(rows) < 1600:
        return "stopped early (%d of 1601 steps)%s" % (
            len(rows), ": motor burnt out" if "burnt out" in info["log"] else "")
    text = "\n".join(rows) + "\n".join(info["final"]) + info["fitness"]
    if re.search(r"nan|inf", text, re.I):
        return "blew up (NaN/inf in trace)"
    for r in rows:
        x, y, z = (float(v) for v in r.split(",")[1:4])
        if abs(x) > 3 or abs(y) > 3 or z > 0.5 or z < -0.05:
            return "blew up (core at %.3f %.3f %.3f)" % (x, y, z)
    for l in info["final"]:
        x, y, z = (float(v) for v in l.split()[2:5])
        if abs(x) > 3 or abs(y) > 3 or z > 0.5 or z < -0.05:
            return "blew up (part %s at %.3f %.3f %.3f)" % (l.split()[1], x, y, z)
    g = os.path.join(work, "geom.txt")
    with open(g, "w") as f:
        f.write(info["geom"])
    p = subprocess.run([sys.executable, os.path.join(HERE, "check_geom.py"), robot, g],
                       stdout=subprocess.PIPE, universal_newlines=True)
    geom_why = "self-intersecting at t=0 (%s)" % p.stdout.strip() if p.returncode != 0 else None
    if not verifier:
        return geom_why
    # RoboGen's BodyVerifier logic with ODE's collision test (verify_body.cpp) decides; the box test is a
    # cross-check (it can differ for boxes that just touch)
    q = subprocess.run([verifier, robot], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    why = "self-intersecting at t=0 (BodyVerifier: %s)" % " ".join(q.stdout.split()[:3]) if q.returncode else None
    if (why is None) != (geom_why is None):
        print("note   %s: BodyVerifier says %r, check_geom.py says %r"
              % (os.path.basename(robot), q.stdout.strip()[:120], p.stdout.strip()), file=sys.stderr)
    return why


def store(info, robot, dest):
    os.makedirs(dest, exist_ok=True)
    shutil.copyfile(robot, os.path.join(dest, "robot.json"))
    with open(os.path.join(dest, "geom.txt"), "w") as f:
        f.write(info["geom"])
    rows = info["rows"]
    # rows of the actuation steps (1, 9, 17, ..., 1601): their in* are exactly what the brain was fed
    keep = [r for i, r in enumerate(rows, 1) if (i - 1) % SUBSAMPLE == 0 or i == len(rows)]
    cols = [j for j, c in enumerate(info["header"].split(",")) if not c.startswith("out")]
    with open(os.path.join(dest, "trace.csv"), "w") as f:
        for r in [info["header"]] + keep:
            v = r.split(",")
            f.write(",".join(v[j] for j in cols) + "\n")
    with open(os.path.join(dest, "final.txt"), "w") as f:
        f.write("\n".join(info["final"]) + "\n")
    with open(os.path.join(dest, "fitness.txt"), "w") as f:
        f.write(info["fitness"] + "\n")


def summary(dest):
    robot = json.load(open(os.path.join(dest, "robot.json")))
    parts = robot["body"]["part"]
    motors = sum(p["type"] in ("ActiveHinge", "ActiveWheel", "ActiveWheg", "Rotator") for p in parts)
    sensors = sum(p["type"] in ("LightSensor", "IrSensor") for p in parts)
    with open(os.path.join(dest, "trace.csv")) as f:
        lines = f.read().split("\n")
    rows = [l for l in lines[1:] if l]
    a = [float(v) for v in rows[0].split(",")[1:3]]
    b = [float(v) for v in rows[-1].split(",")[1:3]]
    disp = math.hypot(b[0] - a[0], b[1] - a[1])
    fit = open(os.path.join(dest, "fitness.txt")).read().strip()
    return len(parts), motors, sensors, fit, disp


def write_index(out):
    names = sorted(d for d in os.listdir(out) if os.path.isfile(os.path.join(out, d, "robot.json")))
    n_move = 0
    with open(os.path.join(out, "index.csv"), "w") as f:
        f.write("name,parts,motors,sensors,fitness,displacement,moves\n")
        for n in names:
            parts, motors, sensors, fit, disp = summary(os.path.join(out, n))
            moves = int(disp >= MOVE_THRESHOLD)
            n_move += moves
            f.write("%s,%d,%d,%d,%s,%.6f,%d\n" % (n, parts, motors, sensors, fit, disp, moves))
    return len(names), n_move


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--viewer", required=True)
    ap.add_argument("--conf", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--verifier", help="robogen-verify-body binary (verify_body.cpp); optional")
    ap.add_argument("--reset", action="store_true", help="remove DIR/*/ and DIR/skipped.txt first")
    ap.add_argument("robots", nargs="+")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.reset:
        for d in os.listdir(a.out):
            p = os.path.join(a.out, d)
            if os.path.isdir(p) and os.path.exists(os.path.join(p, "robot.json")):
                shutil.rmtree(p)
        if os.path.exists(os.path.join(a.out, "skipped.txt")):
            os.remove(os.path.join(a.out, "skipped.txt"))
    conf = os.path.abspath(a.conf)
    skipped = []
    recorded = 0
    for robot in a.robots:
        robot = os.path.abspath(robot)
        name = os.path.basename(robot)
        name = name[:-5] if name.endswith(".json") else name
        work = tempfile.mkdtemp(prefix="rg-rec-")
        try:
            info, why = run_one(a.viewer, conf, robot, work)
            if info is not None:
                why = check(info, robot, work, a.verifier)
            dest = os.path.join(a.out, name)
            if why:
                skipped.append((name, why))
                if os.path.isdir(dest):
                    shutil.rmtree(dest)
                print("skip   %-24s %s" % (name, why))
            else:
                store(info, robot, dest)
                recorded += 1
                print("record %-24s fitness %s" % (name, info["fitness"]))
        finally:
            shutil.rmtree(work, ignore_errors=True)
    if skipped:
        with open(os.path.join(a.out, "skipped.txt"), "a") as f:
            for n, why in skipped:
                f.write("%s: %s\n" % (n, why))
    total, moving = write_index(a.out)
    print("this run: %d recorded, %d skipped; %s: %d robots, %d move >= %.2f m"
          % (recorded, len(skipped), os.path.join(a.out, "index.csv"), total, moving, MOVE_THRESHOLD))


if __name__ == "__main__":
    main()
