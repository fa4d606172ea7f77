// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Scene builders shared by the simulator tests: hand-built bodies, matching brains, inline arenas.

#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::test {

inline body::BodyNode part(const std::string& id, body::PartType type, int slot, int orientation = 0,
                           std::vector<body::BodyNode> children = {}, std::vector<double> params = {}) {
  body::BodyNode n;
  n.id = id;
  n.type = type;
  n.parentSlot = slot;
  n.orientation = orientation;
  n.children = std::move(children);
  n.params = std::move(params);
  return n;
}

inline body::Body bodyWith(std::vector<body::BodyNode> children) {
  body::Body b;
  b.root.children = std::move(children);
  return b;
}

/// A brain matching `body`: linear inputs, one output per motor. Outputs are oscillators with the given
/// amplitude (gain), period and phase step between consecutive motors; amplitude 0 holds every servo at its
/// centre (output 0.5).
inline brain::BrainGenome oscillatorBrain(const body::Body& body, double amplitude, double period = 1.0,
                                          double phaseStep = 0.25) {
  brain::BrainGenome g;
  const body::IoLayout io = body::ioLayout(body);
  int k = 0;
  for (const auto& c : io.inputs) {
    brain::Neuron n;
    n.id = "in" + std::to_string(k++);
    n.layer = brain::Layer::Input;
    n.type = brain::NeuronType::Linear;
    n.bodyPartId = c.partId;
    n.ioId = c.ioId;
    g.neurons.push_back(n);
  }
  k = 0;
  for (const auto& c : io.outputs) {
    brain::Neuron n;
    n.id = "out" + std::to_string(k);
    n.layer = brain::Layer::Output;
    n.type = brain::NeuronType::Oscillator;
    n.bodyPartId = c.partId;
    n.ioId = c.ioId;
    n.gain = amplitude;
    n.period = period;
    n.phaseOffset = phaseStep * k++;
    g.neurons.push_back(n);
  }
  return g;
}

inline robot::Robot robotOf(body::Body body, brain::BrainGenome brain = {}) {
  robot::Robot r;
  r.body = std::move(body);
  r.brain = std::move(brain);
  return r;
}

/// A 4 m arena without walls, obstacles or lights unless added.
inline arena::Arena emptyArena() {
  arena::Arena a;
  a.wallHeight = 0.0;
  return a;
}

}  // namespace recolab::test
