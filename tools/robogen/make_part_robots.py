#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the RoboGen robots that exercise the part types beyond hinges, bricks, bars and sensors: active and
passive wheels, whegs, rotators and the IMU-less core. tools/robogen-record.sh --parts records them with
RoboGen into tests/data/robogen-parts/.

Usage: make_part_robots.py --out DIR [--quad tests/data/robogen/gait-quad-knee/robot.json]"""
import argparse
import json
import os


def imu(core="Core"):
    return [{"id": f"{core}-{i}", "layer": "input", "type": "simple", "bodyPartId": core, "ioId": i, "gain": 1.0}
            for i in range(6)]


def out(part, bias=0.0, osc=None):
    n = {"id": f"{part}-0", "layer": "output", "bodyPartId": part, "ioId": 0, "gain": 1.0}
    if osc is None:
        n.update({"type": "sigmoid", "bias": bias})
    else:
        n.update({"type": "oscillator", "period": osc[0], "phaseOffset": osc[1]})
    return n


def part(pid, ptype, orientation=0, params=None, root=False):
    p = {"id": pid, "type": ptype, "root": root, "orientation": orientation}
    if params is not None:
        p["evolvableParam"] = [{"paramValue": v} for v in params]
    return p


def conn(s, d, slot):
    return {"src": s, "dest": d, "srcSlot": slot, "destSlot": 0}


def robot(parts, conns, neurons):
    return {"id": 1, "body": {"part": parts, "connection": conns}, "brain": {"neuron": neurons}}


def car(kind, r, rp, neurons):
    """Driven wheels on the core's FRONT and BACK faces, passive wheels two bricks ahead (one brick would put
    them inside the driven wheels)."""
    parts = [part("Core", "CoreComponent", root=True), part("WheelL", kind, 0, [r]), part("WheelR", kind, 0, [r]),
             part("Brick1", "FixedBrick"), part("Brick2", "FixedBrick"), part("CasterL", "PassiveWheel", 0, [rp]),
             part("CasterR", "PassiveWheel", 0, [rp])]
    conns = [conn("Core", "WheelL", 2), conn("Core", "WheelR", 3), conn("Core", "Brick1", 1),
             conn("Brick1", "Brick2", 1), conn("Brick2", "CasterL", 2), conn("Brick2", "CasterR", 3)]
    return robot(parts, conns, imu() + neurons)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--quad", default=os.path.join(os.path.dirname(__file__),
                                                   "../../tests/data/robogen/gait-quad-knee/robot.json"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    robots = {}
    # Opposite faces turn the wheels' axes opposite ways: opposite commands drive straight.
    robots["parts-car"] = car("ActiveWheel", 0.04, 0.04, [out("WheelL", 1.0), out("WheelR", -1.0)])
    robots["parts-car-osc"] = car("ActiveWheel", 0.035, 0.03,
                                  [out("WheelL", osc=(2.0, 0.0)), out("WheelR", osc=(2.0, 0.5))])
    robots["parts-whegs"] = car("ActiveWheg", 0.03, 0.03, [out("WheelL", 1.0), out("WheelR", -1.0)])
    # Rotators turning hinged legs about the limbs' axes (RoboGen's Arduino mapping, which its decoder
    # checks, has PWM pins for at most four rotational motors), hinged legs beside them.
    parts, conns, neurons = [part("Core", "CoreComponent", root=True)], [], imu()
    for i, (slot, ph) in enumerate([(0, 0.0), (1, 0.5)]):
        parts += [part(f"Rot{i}", "Rotator"), part(f"Hinge{i}", "ActiveHinge", 1), part(f"Brick{i}", "FixedBrick")]
        conns += [conn("Core", f"Rot{i}", slot), conn(f"Rot{i}", f"Hinge{i}", 1), conn(f"Hinge{i}", f"Brick{i}", 1)]
        neurons += [out(f"Rot{i}", osc=(2.0, ph)), out(f"Hinge{i}", osc=(1.0, ph))]
    robots["parts-rotators"] = robot(parts, conns, neurons)
    # A rotator spinning a brick, and a wheel at the end of a hinge.
    parts = [part("Core", "CoreComponent", root=True), part("Rot", "Rotator"), part("Brick1", "FixedBrick"),
             part("Hinge1", "ActiveHinge"), part("Wheel1", "ActiveWheel", 0, [0.05])]
    conns = [conn("Core", "Rot", 1), conn("Rot", "Brick1", 1), conn("Core", "Hinge1", 0),
             conn("Hinge1", "Wheel1", 1)]
    robots["parts-mixed"] = robot(parts, conns,
                                  imu() + [out("Rot", 0.5), out("Hinge1", osc=(1.0, 0.0)), out("Wheel1", -0.5)])
    # The IMU-less core: a quadruped without the core's six IMU inputs.
    q = json.load(open(a.quad))
    for p in q["body"]["part"]:
        if p["type"] == "CoreComponent":
            p["type"] = "CoreComponentNoIMU"
    q["brain"]["neuron"] = [n for n in q["brain"]["neuron"] if n["layer"] != "input"]
    if "connection" in q["brain"]:
        q["brain"]["connection"] = [c for c in q["brain"]["connection"] if not c["src"].startswith("Core-")]
    robots["parts-noimu-quad"] = q
    for name, r in robots.items():
        with open(os.path.join(a.out, name + ".json"), "w") as f:
            json.dump(r, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
