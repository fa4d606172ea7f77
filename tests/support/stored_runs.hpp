// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared pieces of the run database's tests (tests/core/evolution/run_store*_test.cpp): the small experiment
// they store, and the robots, run states and generation statistics they commit, with values chosen to test
// exactness (fractions not representable in binary, terms not in alphabetical order).

#include <cstdint>
#include <utility>
#include <vector>

#include "recolab/common/rng.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/robot/robot.hpp"
#include "support/experiments.hpp"

namespace recolab::test {

using evolution::Experiment;
using evolution::GenerationStats;
using evolution::RunState;
using evolution::StoredRobot;

inline Experiment smallExperiment() {
  Experiment e;
  e.ea.mu = 2;
  e.ea.lambda = 2;
  test::useOpenArena(e);
  e.fitness.name = "distance";
  return e;
}

inline StoredRobot makeRobot(std::uint64_t id, int generation, std::vector<std::uint64_t> parents,
                             double fitness) {
  Rng rng(id);
  robot::RandomRobotConfig rc;
  StoredRobot s;
  s.robot = robot::randomRobot(rng, rc);
  s.robot.provenance = {
      id, std::move(parents), generation, {"node_insertion", "brain"}, generation ? "mutation" : "random"};
  s.result.robotId = id;
  s.result.score.fitness = fitness;
  s.result.score.terms = {
      {"f_t", 1.0 / 3.0}, {"f_a", 7.25}, {"f_g", 0.0}};  // not alphabetical: order must survive
  s.result.score.reachedGoal = fitness > 5;
  s.result.score.reachTime = fitness > 5 ? 12.5 : -1.0;
  s.result.seconds = 0.5;
  return s;
}

inline RunState stateFor(int generation, std::vector<std::uint64_t> pop, std::uint64_t next) {
  RunState st;
  st.generation = generation;
  st.population = std::move(pop);
  st.rngState = Rng(generation + 100).stateString();
  st.nextRobotId = next;
  return st;
}

inline GenerationStats statsFor(int generation) {
  GenerationStats g;
  g.generation = generation;
  g.best = 1.0 + generation;
  g.mean = 0.1 * 3;  // not exactly representable: must come back bit-identical
  g.evaluations = 2;
  g.seconds = 0.25;
  return g;
}

}  // namespace recolab::test
