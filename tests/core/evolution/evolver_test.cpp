// SPDX-License-Identifier: GPL-3.0-or-later
// The evolution loop with a formula in place of physics (fitness from the genome), so these tests check
// selection, variation bookkeeping, determinism and resume without depending on the simulator.

#include "recolab/evolution/evolver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "support/experiments.hpp"
#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

// Fitness = parts + 0.01 · Σ|w|: bigger bodies and stronger weights win, so selection has something to do.
// Every 7th robot is declared invalid to exercise the invalid path.
EvaluationResult formula(const Experiment&, const robot::Robot& r, std::uint64_t) {
  EvaluationResult res;
  res.robotId = r.provenance.id;
  double w = 0;
  for (const auto& c : r.brain.connections) w += std::abs(c.weight);
  const int parts = body::stats(r.body).parts;
  res.score.fitness = parts + 0.01 * w;
  res.score.terms = {{"f_a", static_cast<double>(parts)}, {"f_d", w}};  // named like A* terms for NSGA-II
  if (r.provenance.id % 7 == 0) {
    res.valid = false;
    res.invalidReason = "formula: every 7th robot";
    res.score = fitness::Score{};
  }
  return res;
}

// The shared tiny run, a little larger and with more body mutation (so selection and variation have bodies
// to work on), in the open arena.
Experiment tinyExperiment() {
  Experiment e = test::tinyExperiment({.mu = 5, .lambda = 6, .generations = 4, .maxParts = 6});
  e.body.mutation.nodeInsertion = 0.3;
  e.body.mutation.subtreeRemoval = 0.3;
  test::useOpenArena(e);
  return e;
}

struct RunSnapshot {
  std::vector<StoredRobot> robots;
  std::vector<GenerationStats> stats;
  RunState state;
};

bool sameRobots(const std::vector<StoredRobot>& a, const std::vector<StoredRobot>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i].robot == b[i].robot) || !(a[i].result == b[i].result)) return false;
  return true;
}

void expectSameRun(const RunSnapshot& a, const RunSnapshot& b) {
  EXPECT_TRUE(sameRobots(a.robots, b.robots));
  EXPECT_EQ(a.stats, b.stats);
  EXPECT_EQ(a.state.population, b.state.population);
  EXPECT_EQ(a.state.rngState, b.state.rngState);
  EXPECT_EQ(a.state.nextRobotId, b.state.nextRobotId);
  EXPECT_EQ(a.state.generation, b.state.generation);
}

RunSnapshot snapshot(const RunStore& s) {
  return {s.allRobots(), s.stats(), s.state()};
}

RunSnapshot evolve(const Experiment& e, const std::string& name, int threads, int until) {
  const auto file = test::scratchDir("evolver-" + name) / "run.db";
  auto store = RunStore::create(file, e);
  auto ex = makeThreadExecutor(threads, formula);
  Evolver ev(store, *ex);
  EXPECT_EQ(ev.run(until), until);
  return snapshot(store);
}

TEST(Evolver, PlusKeepsTheBestOfParentsAndChildren) {
  const Experiment e = tinyExperiment();
  const auto file = test::scratchDir("evolver-plus") / "run.db";
  auto store = RunStore::create(file, e);
  auto ex = makeThreadExecutor(1, formula);
  Evolver(store, *ex).run(e.ea.generations);

  const auto all = store.allRobots();
  ASSERT_EQ(all.size(), static_cast<std::size_t>(e.ea.mu + e.ea.generations * e.ea.lambda));
  for (int g = 1; g <= e.ea.generations; ++g) {
    // Expected survivors, recomputed here: previous population then this generation's children, stable by
    // fitness (invalid = 0).
    std::vector<StoredRobot> cand = store.population(g - 1);
    for (const auto& r : all)
      if (r.robot.provenance.generation == g) cand.push_back(r);
    std::vector<std::size_t> idx(cand.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    auto fit = [&](std::size_t i) { return cand[i].result.valid ? cand[i].result.score.fitness : 0.0; };
    std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return fit(a) > fit(b); });
    const auto pop = store.population(g);
    ASSERT_EQ(pop.size(), static_cast<std::size_t>(e.ea.mu));
    for (int k = 0; k < e.ea.mu; ++k)
      EXPECT_EQ(pop[static_cast<std::size_t>(k)].robot.provenance.id,
                cand[idx[static_cast<std::size_t>(k)]].robot.provenance.id);
    // Elitism: the best never gets worse.
    EXPECT_GE(store.stats()[static_cast<std::size_t>(g)].best,
              store.stats()[static_cast<std::size_t>(g - 1)].best);
  }
}

TEST(Evolver, CommaKeepsOnlyChildren) {
  Experiment e = tinyExperiment();
  e.ea.plus = false;
  const auto file = test::scratchDir("evolver-comma") / "run.db";
  auto store = RunStore::create(file, e);
  auto ex = makeThreadExecutor(1, formula);
  Evolver(store, *ex).run(e.ea.generations);
  for (int g = 1; g <= e.ea.generations; ++g) {
    const auto pop = store.population(g);
    ASSERT_EQ(pop.size(), static_cast<std::size_t>(e.ea.mu));
    for (const auto& r : pop) EXPECT_EQ(r.robot.provenance.generation, g);
    for (std::size_t k = 1; k < pop.size(); ++k)
      EXPECT_GE(pop[k - 1].result.valid ? pop[k - 1].result.score.fitness : 0.0,
                pop[k].result.valid ? pop[k].result.score.fitness : 0.0);
  }
}

TEST(Evolver, ProvenanceIdsAndStatsBookkeeping) {
  const Experiment e = tinyExperiment();
  const RunSnapshot r = evolve(e, "bookkeeping", 1, e.ea.generations);
  std::set<std::uint64_t> ids;
  for (const auto& s : r.robots) {
    const auto& p = s.robot.provenance;
    EXPECT_TRUE(ids.insert(p.id).second);
    EXPECT_EQ(p.id, s.result.robotId);
    if (p.generation == 0) {
      EXPECT_TRUE(p.parents.empty());
      EXPECT_EQ(p.origin, "random");
    } else {
      ASSERT_EQ(p.parents.size(), 1u);
      EXPECT_LT(p.parents[0], p.id);
      EXPECT_EQ(p.origin, "mutation");
    }
    EXPECT_TRUE(!robot::checkRobot(s.robot, e.body.constraints)) << "robot " << p.id;
    if (p.id % 7 == 0) {
      EXPECT_FALSE(s.result.valid);
    }
  }
  EXPECT_EQ(*ids.begin(), 1u);
  EXPECT_EQ(r.state.nextRobotId, 1u + r.robots.size());
  ASSERT_EQ(r.stats.size(), static_cast<std::size_t>(e.ea.generations + 1));
  for (const auto& s : r.stats) {
    EXPECT_EQ(s.evaluations, s.generation == 0 ? e.ea.mu : e.ea.lambda);
    EXPECT_NEAR(s.inbreeding, 1.0 - std::pow(1.0 - 1.0 / (2.0 * e.ea.mu), s.generation), test::kTight);
    EXPECT_GT(s.diversity, 0.0);
    EXPECT_LE(s.diversity, 1.0);
  }
  int invalid = 0;
  for (const auto& s : r.robots) invalid += s.result.valid ? 0 : 1;
  int counted = 0;
  for (const auto& s : r.stats) counted += s.invalid;
  EXPECT_EQ(invalid, counted);
}

TEST(Evolver, SameSeedSameDatabaseDifferentSeedDifferent) {
  Experiment e = tinyExperiment();
  const RunSnapshot a = evolve(e, "seed-a", 1, 3);
  const RunSnapshot b = evolve(e, "seed-b", 1, 3);
  expectSameRun(a, b);
  e.seed = 6;
  const RunSnapshot c = evolve(e, "seed-c", 1, 3);
  EXPECT_FALSE(sameRobots(a.robots, c.robots));
}

TEST(Evolver, ThreadCountDoesNotChangeResults) {
  Experiment e = tinyExperiment();
  e.ea.crossoverProbability = 0.5;
  expectSameRun(evolve(e, "threads-1", 1, 3), evolve(e, "threads-2", 2, 3));
}

TEST(Evolver, ResumeAfterReopenEqualsUninterrupted) {
  Experiment e = tinyExperiment();
  e.ea.crossoverProbability = 0.3;
  const RunSnapshot straight = evolve(e, "resume-straight", 1, 3);

  const auto file = test::scratchDir("evolver-resume") / "run.db";
  {
    auto store = RunStore::create(file, e);
    auto ex = makeThreadExecutor(1, formula);
    EXPECT_EQ(Evolver(store, *ex).run(1), 1);
  }  // closed, as after a crash
  auto store = RunStore::open(file);
  EXPECT_EQ(store.state().generation, 1);
  auto ex = makeThreadExecutor(2, formula);
  EXPECT_EQ(Evolver(store, *ex).run(3), 3);
  expectSameRun(straight, snapshot(store));
}

TEST(Evolver, StopDiscardsTheUnfinishedGeneration) {
  const Experiment e = tinyExperiment();
  const auto file = test::scratchDir("evolver-stop") / "run.db";
  auto store = RunStore::create(file, e);
  RunControl control;
  int evaluated = 0;
  // Ask to stop in the middle of generation 2's evaluations.
  auto ex = makeThreadExecutor(1, [&](const Experiment& x, const robot::Robot& r, std::uint64_t s) {
    if (r.provenance.generation == 2 && ++evaluated == 3) control.stop = true;
    return formula(x, r, s);
  });
  EXPECT_EQ(Evolver(store, *ex).run(4, &control), 1);
  EXPECT_EQ(store.state().generation, 1);
  EXPECT_EQ(store.allRobots().size(), static_cast<std::size_t>(e.ea.mu + e.ea.lambda));
  EXPECT_EQ(evaluated, 3);  // no evaluation started after the stop

  // Resuming gives the same as a run never stopped.
  auto ex2 = makeThreadExecutor(1, formula);
  Evolver(store, *ex2).run(4);
  expectSameRun(evolve(e, "stop-straight", 1, 4), snapshot(store));
}

TEST(Evolver, BrainOnlyKeepsBodiesAndSeedRobotsStartThePopulation) {
  Experiment e = tinyExperiment();
  e.ea.evolveBody = false;
  // A seed robot from a file: first in generation 0, origin "file".
  Rng rng(99);
  robot::RandomRobotConfig rc;
  robot::Robot seedRobot = robot::randomRobot(rng, rc);
  const auto dir = test::scratchDir("evolver-seed");
  robot::saveRobot(dir / "seed.json", seedRobot);
  e.seedRobots = {(dir / "seed.json").string()};
  const auto file = dir / "run.db";
  auto store = RunStore::create(file, e);
  auto ex = makeThreadExecutor(1, formula);
  Evolver(store, *ex).run(2);
  const auto first = store.robot(1);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->robot.provenance.origin, "file");
  EXPECT_EQ(first->robot.body, seedRobot.body);
  EXPECT_EQ(first->robot.brain, seedRobot.brain);
  for (const auto& r : store.allRobots()) {
    if (r.robot.provenance.generation == 0) continue;
    const auto parent = store.robot(r.robot.provenance.parents.at(0));
    ASSERT_TRUE(parent);
    EXPECT_EQ(r.robot.body, parent->robot.body);  // bodies never change
    for (const auto& op : r.robot.provenance.operators) EXPECT_EQ(op, "brain");
  }
}

TEST(Evolver, MultiObjectiveRanksWithNsga2) {
  Experiment e = tinyExperiment();
  e.fitness.name = "nsga2";
  e.fitness.objectives = {"f_a", "f_d"};
  const RunSnapshot r = evolve(e, "nsga2", 1, 2);
  // Front 1 of the final population: no survivor is dominated by a robot that was discarded.
  const auto& pop = r.robots;
  std::set<std::uint64_t> kept(r.state.population.begin(), r.state.population.end());
  auto obj = [](const StoredRobot& s, int k) {
    return s.result.valid ? s.result.score.terms.at(static_cast<std::size_t>(k)).second : 0.0;
  };
  const auto best = std::find_if(pop.begin(), pop.end(), [&](const StoredRobot& s) {
    return s.robot.provenance.id == r.state.population.front();
  });
  ASSERT_NE(best, pop.end());
  for (const auto& s : pop) {
    if (kept.count(s.robot.provenance.id) || !s.result.valid || s.robot.provenance.generation != 2) continue;
    if (!best->result.valid) continue;
    const bool dominates = obj(s, 0) >= obj(*best, 0) && obj(s, 1) >= obj(*best, 1) &&
                           (obj(s, 0) > obj(*best, 0) || obj(s, 1) > obj(*best, 1));
    EXPECT_FALSE(dominates) << "discarded robot " << s.robot.provenance.id << " dominates the top-ranked one";
  }
}

TEST(Executor, FactoryKnowsThreadsAndExplainsMpi) {
  EXPECT_EQ(makeExecutor("threads", 1)->name(), "threads");
  const auto names = executorNames();
  if (std::find(names.begin(), names.end(), "mpi") == names.end()) {
    try {
      makeExecutor("mpi", 1);
      FAIL() << "expected an error";
    } catch (const Error& ex) {
      EXPECT_NE(std::string(ex.what()).find("not built with MPI"), std::string::npos) << ex.what();
    }
  }
  EXPECT_THROW(makeExecutor("carrier-pigeon", 1), Error);
}

}  // namespace
}  // namespace recolab::evolution
