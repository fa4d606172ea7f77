#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Write random and hand-designed planar RoboGen robots (RoboGen JSON robot messages).

The robots are inputs for tools/robogen-record.sh, which runs them in RoboGen's own simulator and stores
the reference data in tests/data/robogen/. Python 3, standard library only; the output is a pure function
of the arguments (same --seed, same files).

    python3 tools/robogen/make_robots.py --out DIR [--count 60] [--seed 1] [--no-gaits]

Writes DIR/rand-NNN.json (random robots) and DIR/gait-*.json (hand-designed gaits).

RoboGen rules followed (lis-epfl/robogen 8b710b9, built with ENFORCE_PLANAR, src/PartList.cpp, src/Robot.cpp):
  * CoreComponent (root) takes children on faces 0..3; FixedBrick hangs from face 0, children on 1..3;
    ActiveHinge, PassiveHinge, ParametricJoint hang from slot 0, one child on slot 1; LightSensor and
    IrSensor are leaves. destSlot is always 0. Orientation 0..3 on every part.
  * ParametricJoint: 3 evolvableParam in RoboGen units: length [0.02, 0.1] m, tilt [-90, 90] deg,
    rotation 0 deg (planar).
  * Inputs: core 6 IMU (ioId 0..5), each LightSensor / IrSensor 1 (ioId 0). Outputs: 1 per ActiveHinge.
  * Limits: <= 8 output neurons (MAX_OUTPUT_NEURONS), <= 20 inputs, <= 20 hidden neurons; analog pins
    (light + IR sensors) <= 4; digital pins (servos) <= 12 + (4 - analog pins).
  * Hidden neurons carry a bodyPartId (the core here).
The JSON loader of robogen-file-viewer does not run RoboGen's BodyVerifier (self-intersection check);
tools/robogen/check_geom.py does that on the recorded geometry, and the recorder skips offenders.
"""
import argparse
import json
import math
import os
import random

CORE = "CoreComponent"
BRICK = "FixedBrick"
AHINGE = "ActiveHinge"
PHINGE = "PassiveHinge"
PJOINT = "ParametricJoint"
LIGHT = "LightSensor"
IR = "IrSensor"

CHILD_SLOTS = {CORE: [0, 1, 2, 3], BRICK: [1, 2, 3], AHINGE: [1], PHINGE: [1], PJOINT: [1], LIGHT: [], IR: []}
PREFIX = {CORE: "Core", BRICK: "Brick", AHINGE: "Hinge", PHINGE: "Passive", PJOINT: "Param", LIGHT: "Light",
          IR: "Ir"}
MAX_MOTORS = 8
MAX_ANALOG = 4


def r6(v):
    return round(float(v), 6)


class Builder:
    """Accumulates parts, connections and the neurons that go with them."""

    def __init__(self, core_orientation=0):
        self.parts = [{"id": "Core", "type": CORE, "root": True, "orientation": core_orientation}]
        self.conns = []
        self.count = {}

    def add(self, parent, slot, ptype, orientation, params=None, pid=None):
        if pid is None:
            n = self.count.get(ptype, 0) + 1
            self.count[ptype] = n
            pid = "%s%d" % (PREFIX[ptype], n)
        part = {"id": pid, "type": ptype, "root": False, "orientation": orientation}
        if ptype == PJOINT:
            length, tilt = params
            part["evolvableParam"] = [{"paramValue": r6(length)}, {"paramValue": r6(tilt)}, {"paramValue": 0.0}]
        self.parts.append(part)
        self.conns.append({"src": parent, "dest": pid, "srcSlot": slot, "destSlot": 0})
        return pid

    def motors(self):
        return [p["id"] for p in self.parts if p["type"] == AHINGE]

    def sensors(self):
        return [p["id"] for p in self.parts if p["type"] in (LIGHT, IR)]

    def robot(self, outputs, hidden=(), weights=(), rid=1):
        """outputs: {motor part id: neuron dict without id/layer/bodyPartId/ioId}."""
        neurons = []
        for i in range(6):
            neurons.append({"id": "Core-%d" % i, "layer": "input", "type": "simple", "bodyPartId": "Core",
                            "ioId": i, "gain": 1.0})
        for s in self.sensors():
            neurons.append({"id": s + "-0", "layer": "input", "type": "simple", "bodyPartId": s, "ioId": 0,
                            "gain": 1.0})
        for m in self.motors():
            n = {"id": m + "-0", "layer": "output"}
            n.update(outputs[m])
            n["bodyPartId"] = m
            n["ioId"] = 0
            neurons.append(n)
        for h in hidden:
            neurons.append(h)
        brain = {"neuron": neurons}
        if weights:
            brain["connection"] = [{"src": s, "dest": d, "weight": r6(w)} for (s, d, w) in weights]
        assert len(self.motors()) <= MAX_MOTORS and len(self.sensors()) <= MAX_ANALOG
        return {"id": rid, "body": {"part": self.parts, "connection": self.conns}, "brain": brain}


def osc(period, phase, gain):
    return {"type": "oscillator", "period": r6(period), "phaseOffset": r6(phase % 1.0), "gain": r6(gain)}


def sig(bias, gain=1.0):
    return {"type": "sigmoid", "bias": r6(bias), "gain": r6(gain)}


# ----------------------------------------------------------------------------------------------- random

def random_robot(rng, rid):
    while True:                          # every random robot gets at least one motor
        r = _random_robot(rng, rid)
        if r is not None:
            return r


def _random_robot(rng, rid):
    b = Builder(core_orientation=rng.randrange(4))
    target = rng.randint(4, 14)          # parts, including the core
    max_sensors = rng.choice([0, 1, 1, 2, 2, 3, 4])
    free = [("Core", s) for s in CHILD_SLOTS[CORE]]
    n_motor = n_sensor = 0
    while len(b.parts) < target and free:
        parent, slot = free.pop(rng.randrange(len(free)))
        choices = [(BRICK, 25), (PJOINT, 15), (PHINGE, 10)]
        if n_motor < MAX_MOTORS:
            choices.append((AHINGE, 35))
        if n_sensor < max_sensors:
            choices += [(LIGHT, 8), (IR, 8)]
        if len(free) == 0 and len(b.parts) < target - 1:   # keep the tree growing: no leaf on the last slot
            choices = [c for c in choices if c[0] not in (LIGHT, IR)]
        total = sum(w for _, w in choices)
        x = rng.uniform(0, total)
        for ptype, w in choices:
            x -= w
            if x <= 0:
                break
        params = None
        if ptype == PJOINT:
            params = (rng.uniform(0.02, 0.1), rng.uniform(-90.0, 90.0))
        pid = b.add(parent, slot, ptype, rng.randrange(4), params)
        n_motor += ptype == AHINGE
        n_sensor += ptype in (LIGHT, IR)
        free += [(pid, s) for s in CHILD_SLOTS[ptype]]
    if n_motor == 0:
        return None
    motors = b.motors()
    inputs = ["Core-%d" % i for i in range(6)] + [s + "-0" for s in b.sensors()]
    kind = rng.random()
    outputs, hidden, weights = {}, [], []
    if kind < 0.70:                      # all oscillators
        for m in motors:
            outputs[m] = osc(rng.uniform(0.5, 2.0), rng.random(), rng.uniform(0.5, 1.0))
        kind = "osc"
    else:                                # sigmoid outputs (some or all), fed by inputs and hidden oscillators
        n_hidden = rng.choice([0, 1, 1, 2])
        for h in range(n_hidden):
            hn = {"id": "Hidden-%d" % h, "layer": "hidden", "bodyPartId": "Core", "ioId": h}
            hn.update(osc(rng.uniform(0.5, 2.0), rng.random(), rng.uniform(0.5, 1.0)))
            hidden.append(hn)
        all_sig = rng.random() < 0.5
        for m in motors:
            if all_sig or rng.random() < 0.5:
                outputs[m] = sig(rng.uniform(-1.0, 1.0), rng.uniform(0.5, 2.0))
                for src in inputs:
                    if rng.random() < 0.5:
                        # IMU pitch/roll/yaw (ioId 3..5) are in degrees: smaller weights there
                        scale = 0.05 if src in ("Core-3", "Core-4", "Core-5") else 2.0
                        weights.append((src, m + "-0", rng.uniform(-scale, scale)))
                for h in hidden:
                    weights.append((h["id"], m + "-0", rng.uniform(-4.0, 4.0)))
                if rng.random() < 0.3:   # recurrent connection from another output
                    other = rng.choice(motors)
                    weights.append((other + "-0", m + "-0", rng.uniform(-2.0, 2.0)))
            else:
                outputs[m] = osc(rng.uniform(0.5, 2.0), rng.random(), rng.uniform(0.5, 1.0))
        kind = "sig"
    return b.robot(outputs, hidden, weights, rid), kind


# ----------------------------------------------------------------------------------------- hand gaits

def gait_quad(hip_o, knee, period=1.0):
    """Four legs on the core faces; a hip hinge + brick, optionally knee hinge + brick. Trot phases."""
    b = Builder()
    out = {}
    phase = {0: 0.0, 1: 0.5, 2: 0.25, 3: 0.75}
    for face in range(4):
        h = b.add("Core", face, AHINGE, hip_o)
        out[h] = osc(period, phase[face], 1.0)
        u = b.add(h, 1, BRICK, 0)
        if knee:
            k = b.add(u, 1, AHINGE, 0)
            out[k] = osc(period, phase[face] + 0.25, 1.0)
            b.add(k, 1, BRICK, 0)
    return b, out


def gait_biped(hip_o, knee_o, period=1.0):
    """Two legs (core faces 0 and 1): hip hinge, brick, knee hinge, brick. Legs half a period apart."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 0.5)):
        h = b.add("Core", face, AHINGE, hip_o)
        out[h] = osc(period, ph, 1.0)
        u = b.add(h, 1, BRICK, 0)
        k = b.add(u, 1, AHINGE, knee_o)
        out[k] = osc(period, ph + 0.25, 1.0)
        b.add(k, 1, BRICK, 0)
    return b, out


def gait_snake(orientation, n_seg, period=1.0, lag=0.2, both_ends=False):
    """A chain hinge-brick-hinge-brick... off core face 2 (and 3): travelling wave with phase lag."""
    b = Builder()
    out = {}
    faces = [2, 3] if both_ends else [2]
    for face in faces:
        parent, slot = "Core", face
        for i in range(n_seg):
            h = b.add(parent, slot, AHINGE, orientation)
            sign = 1 if face == 2 else -1
            out[h] = osc(period, sign * lag * (i + 1), 1.0)
            parent, slot = b.add(h, 1, BRICK, 0), 1
    return b, out


def gait_paddle(period=0.8):
    """Two side paddles (passive-hinge tipped) plus a param-joint tail with a light sensor."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 0.0)):
        h = b.add("Core", face, AHINGE, 1)
        out[h] = osc(period, ph, 1.0)
        u = b.add(h, 1, BRICK, 0)
        k = b.add(u, 1, AHINGE, 0)
        out[k] = osc(period, ph + 0.25, 1.0)
        b.add(k, 1, PHINGE, 1)
    t = b.add("Core", 3, PJOINT, 0, (0.05, -20.0))
    b.add(t, 1, LIGHT, 0)
    b.add("Core", 2, IR, 0)
    return b, out


def gait_hexapod(period=1.0):
    """Core with bricks front and back; six hinge+brick legs on the core and brick sides. Tripod phases."""
    b = Builder()
    out = {}
    front = b.add("Core", 2, BRICK, 0)
    back = b.add("Core", 3, BRICK, 0)
    legs = [("Core", 0, 0.0), ("Core", 1, 0.5), (front, 2, 0.5), (front, 3, 0.0), (back, 2, 0.0),
            (back, 3, 0.5)]
    for parent, slot, ph in legs:
        h = b.add(parent, slot, AHINGE, 1)
        out[h] = osc(period, ph, 1.0)
        b.add(h, 1, BRICK, 0)
    return b, out


def gait_param_legs(period=1.0, tilt=-45.0):
    """Four hinge legs ending in tilted parametric joints (feet)."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 0.5), (2, 0.25), (3, 0.75)):
        h = b.add("Core", face, AHINGE, 1)
        out[h] = osc(period, ph, 1.0)
        b.add(h, 1, PJOINT, 0, (0.04, tilt))
    return b, out


def gait_param_snake(period=1.0):
    """Hinge chain with parametric-joint links (straight, tilt 0) between the hinges."""
    b = Builder()
    out = {}
    parent, slot = "Core", 2
    for i in range(4):
        h = b.add(parent, slot, AHINGE, 1)
        out[h] = osc(period, 0.2 * (i + 1), 1.0)
        parent, slot = b.add(h, 1, PJOINT, 0, (0.03 + 0.01 * i, 0.0)), 1
    return b, out


def gait_sigmoid_starfish(period=1.0):
    """Starfish-like 4 legs driven by sigmoid outputs fed by two hidden oscillators (and weakly by the IMU)."""
    b = Builder()
    out = {}
    weights = []
    hidden = []
    for h, ph in ((0, 0.0), (1, 0.25)):
        hn = {"id": "Hidden-%d" % h, "layer": "hidden", "bodyPartId": "Core", "ioId": h}
        hn.update(osc(period, ph, 1.0))
        hidden.append(hn)
    for face in range(4):
        m = b.add("Core", face, AHINGE, 1)
        b.add(m, 1, BRICK, 0)
        out[m] = sig(0.0, 1.0)
        sign = 1.0 if face in (0, 3) else -1.0
        weights.append(("Hidden-%d" % (face % 2), m + "-0", 6.0 * sign))
        weights.append(("Core-4", m + "-0", 0.02 * sign))
    return b, out, hidden, weights


def gait_sensor_snake(period=1.0):
    """Snake with a light sensor on the tail and an IR sensor on the head; sigmoid outputs mix a hidden
    oscillator with the sensors."""
    b = Builder()
    out = {}
    weights = []
    hn = {"id": "Hidden-0", "layer": "hidden", "bodyPartId": "Core", "ioId": 0}
    hn.update(osc(period, 0.0, 1.0))
    parent, slot = "Core", 2
    for i in range(4):
        h = b.add(parent, slot, AHINGE, 1)
        if i % 2 == 0:
            out[h] = sig(0.0, 1.0)
            weights.append(("Hidden-0", h + "-0", 5.0 if i == 0 else -5.0))
        else:
            out[h] = osc(period, 0.2 * (i + 1), 1.0)
        parent, slot = b.add(h, 1, BRICK, 0), 1
    b.add(parent, slot, LIGHT, 0)
    b.add("Core", 3, IR, 0)
    for m in b.motors():
        if out[m]["type"] == "sigmoid":
            weights.append(("Light1-0", m + "-0", 1.5))
            weights.append(("Ir1-0", m + "-0", -1.5))
    return b, out, [hn], weights


def gait_tripod(period=1.0, hip_o=1):
    """Three hinge + brick legs on core faces 0, 1 and 2, a third of a period apart."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 1.0 / 3.0), (2, 2.0 / 3.0)):
        h = b.add("Core", face, AHINGE, hip_o)
        out[h] = osc(period, ph, 1.0)
        b.add(h, 1, BRICK, 0)
    return b, out


def gait_quad_long(period=1.0):
    """Four legs of a hip hinge and two bricks each: longer levers than gait_quad's."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 0.5), (2, 0.25), (3, 0.75)):
        h = b.add("Core", face, AHINGE, 1)
        out[h] = osc(period, ph, 1.0)
        b.add(b.add(h, 1, BRICK, 0), 1, BRICK, 0)
    return b, out


def gait_starfish_knee(period=1.0):
    """Four legs of hinge, brick, hinge, brick, every hinge bending in the vertical plane (orientation 1),
    each knee a quarter period behind its hip."""
    b = Builder()
    out = {}
    for face, ph in ((0, 0.0), (1, 0.5), (2, 0.25), (3, 0.75)):
        h = b.add("Core", face, AHINGE, 1)
        out[h] = osc(period, ph, 1.0)
        k = b.add(b.add(h, 1, BRICK, 0), 1, AHINGE, 1)
        out[k] = osc(period, ph + 0.25, 1.0)
        b.add(k, 1, BRICK, 0)
    return b, out


def hand_gaits():
    g = {}
    g["gait-quad-hip1"] = gait_quad(1, False)
    g["gait-quad-hip0"] = gait_quad(0, False)
    g["gait-quad-knee"] = gait_quad(1, True)
    g["gait-quad-knee-fast"] = gait_quad(1, True, period=0.6)
    g["gait-biped-10"] = gait_biped(1, 0)
    g["gait-biped-01"] = gait_biped(0, 1)
    g["gait-biped-11"] = gait_biped(1, 1)
    g["gait-biped-01-slow"] = gait_biped(0, 1, period=1.6)
    g["gait-snake-o1"] = gait_snake(1, 4)
    g["gait-snake-o0"] = gait_snake(0, 4)
    g["gait-snake2-o1"] = gait_snake(1, 3, both_ends=True)
    g["gait-snake-o1-fast"] = gait_snake(1, 5, period=0.6, lag=0.15)
    g["gait-snake-o1-slow"] = gait_snake(1, 3, period=1.8, lag=0.3)
    g["gait-snake-o3"] = gait_snake(3, 4, period=0.8, lag=0.25)
    g["gait-paddle"] = gait_paddle()
    g["gait-hexapod"] = gait_hexapod()
    g["gait-param-legs"] = gait_param_legs()
    g["gait-param-legs-up"] = gait_param_legs(period=0.7, tilt=60.0)
    g["gait-param-snake"] = gait_param_snake()
    # A second set (recorded 2026-12-25): variants of the gaits above and three new bodies, added so that
    # more than 20 of the moving robots are ones RoboGen reproduces under perturbation of its start.
    g["gait-quad-hip0-knee"] = gait_quad(0, True)
    g["gait-quad-hip1-slow"] = gait_quad(1, False, period=1.5)
    g["gait-quad-knee-slow"] = gait_quad(1, True, period=1.4)
    g["gait-biped-10-fast"] = gait_biped(1, 0, period=0.7)
    g["gait-biped-10-slow"] = gait_biped(1, 0, period=1.5)
    g["gait-biped-00"] = gait_biped(0, 0)
    g["gait-snake-o1-6"] = gait_snake(1, 6, lag=0.15)
    g["gait-snake-o0-3"] = gait_snake(0, 3, period=0.8)
    g["gait-snake-o3-slow"] = gait_snake(3, 3, period=1.4, lag=0.3)
    g["gait-snake2-o1-fast"] = gait_snake(1, 3, period=0.6, both_ends=True)
    g["gait-param-legs-flat"] = gait_param_legs(tilt=-20.0)
    g["gait-param-legs-slow"] = gait_param_legs(period=1.5, tilt=30.0)
    g["gait-param-legs-fast"] = gait_param_legs(period=0.6, tilt=-60.0)
    g["gait-tripod"] = gait_tripod()
    g["gait-tripod-o0"] = gait_tripod(period=0.8, hip_o=0)
    g["gait-quad-long"] = gait_quad_long()
    g["gait-starfish-knee"] = gait_starfish_knee()
    robots = {k: b.robot(out) for k, (b, out) in g.items()}
    for name, fn in (("gait-sigmoid-starfish", gait_sigmoid_starfish), ("gait-sensor-snake", gait_sensor_snake)):
        b, out, hidden, weights = fn()
        robots[name] = b.robot(out, hidden, weights)
    return robots


def dump(robot, f):
    """JSON with one part / connection / neuron per line (compact, diff-friendly)."""
    c = lambda v: json.dumps(v, separators=(", ", ": "))
    def lst(items):
        return "[\n  " + ",\n  ".join(c(v) for v in items) + "]" if items else "[]"
    body, brain = robot["body"], robot["brain"]
    f.write('{"id": %d,\n "body": {"part": %s,\n  "connection": %s},\n "brain": {"neuron": %s'
            % (robot["id"], lst(body["part"]), lst(body["connection"]), lst(brain["neuron"])))
    if "connection" in brain:
        f.write(',\n  "connection": %s' % lst(brain["connection"]))
    f.write("}}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--count", type=int, default=60)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--first", type=int, default=0, help="number of the first random robot")
    ap.add_argument("--no-gaits", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rng = random.Random(a.seed)
    for i in range(a.first + a.count):
        robot, kind = random_robot(rng, i + 1)
        if i < a.first:
            continue
        with open(os.path.join(a.out, "rand-%03d.json" % i), "w") as f:
            dump(robot, f)
    if not a.no_gaits:
        for name, robot in hand_gaits().items():
            with open(os.path.join(a.out, name + ".json"), "w") as f:
                dump(robot, f)


if __name__ == "__main__":
    main()
