// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/evolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include "recolab/body/mutation.hpp"
#include "recolab/evolution/population_stats.hpp"
#if __has_include("recolab/fitness/nsga2.hpp")
#include "recolab/fitness/nsga2.hpp"
#define RECOLAB_HAVE_NSGA2 1
#endif

namespace recolab::evolution {

namespace {

using Clock = std::chrono::steady_clock;

// Resets the executor's control when the run ends, however it ends.
class ControlScope {
 public:
  ControlScope(Executor& ex, RunControl* control) : ex_(ex), previous_(ex.control()) {
    ex.setControl(control);
  }
  ~ControlScope() { ex_.setControl(previous_); }
  ControlScope(const ControlScope&) = delete;
  ControlScope& operator=(const ControlScope&) = delete;

 private:
  Executor& ex_;
  RunControl* previous_;
};

bool stopRequested(const RunControl* control) {
  return control && control->stop.load();
}

double selectionFitness(const EvaluationResult& r) {
  return r.valid ? r.score.fitness : 0.0;
}

// Lamarckian write-back: the learned weights become the genome the robot passes on.
void applyLearning(const Experiment& e, StoredRobot& sr) {
  const auto& l = sr.result.learning;
  if (e.learning.enabled && e.learning.writeBack && l && !l->skipped && l->valid && sr.result.valid)
    sr.robot.brain = l->learned;
}

// Indices of the best `mu` candidates, best first: scalar fitness, or NSGA-II over the configured terms.
std::vector<int> rankCandidates(const Experiment& e, const std::vector<StoredRobot>& candidates, int mu) {
  if (fitness::isMultiObjective(e.fitness)) {
#ifdef RECOLAB_HAVE_NSGA2
    std::vector<std::vector<double>> objectives;
    objectives.reserve(candidates.size());
    for (const auto& c : candidates) {
      std::vector<double> o;
      for (const auto& name : e.fitness.objectives)
        o.push_back(c.result.valid ? c.result.score.term(name, 0.0) : 0.0);
      objectives.push_back(std::move(o));
    }
    return fitness::nsga2Select(objectives, mu);
#endif
  }
  std::vector<double> f;
  f.reserve(candidates.size());
  for (const auto& c : candidates) f.push_back(selectionFitness(c.result));
  return bestIndices(f, mu);
}

RunState makeState(int generation, const std::vector<StoredRobot>& population, const Rng& rng,
                   std::uint64_t nextId) {
  RunState st;
  st.generation = generation;
  for (const auto& p : population) st.population.push_back(p.robot.provenance.id);
  st.rngState = rng.stateString();
  st.nextRobotId = nextId;
  return st;
}

}  // namespace

std::vector<int> binaryTournament(const std::vector<double>& fitness, int count, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(fitness.size());
  if (n == 0) throw Error("binary tournament on an empty population");
  std::vector<int> picks;
  picks.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int k = 0; k < count; ++k) {
    if (n == 1) {
      picks.push_back(0);
      continue;
    }
    // Two distinct contestants, uniformly: the second is drawn from the n-1 others.
    const auto a = rng.below(n);
    auto b = rng.below(n - 1);
    if (b >= a) ++b;
    const auto fa = fitness[a], fb = fitness[b];
    const auto winner = (fa > fb || (fa == fb && a < b)) ? a : b;
    picks.push_back(static_cast<int>(winner));
  }
  return picks;
}

std::vector<int> bestIndices(const std::vector<double>& fitness, int mu) {
  std::vector<int> idx(fitness.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
  });
  if (mu >= 0 && static_cast<std::size_t>(mu) < idx.size()) idx.resize(static_cast<std::size_t>(mu));
  return idx;
}

robot::Robot makeChild(const Experiment& e, std::uint64_t runSeed, std::uint64_t id, int generation,
                       const robot::Robot& a, const robot::Robot* b) {
  robot::Robot child = a;
  Rng rng(deriveSeed(runSeed, id, Purpose::Variation));
  robot::Provenance prov;
  prov.id = id;
  prov.generation = generation;
  prov.parents = {a.provenance.id};
  prov.origin = "mutation";
  if (e.ea.evolveBody) {
    if (b && rng.chance(e.ea.crossoverProbability)) {
      child.body =
          body::crossoverBodies(a.body, b->body, rng, e.body.constraints, e.body.mutation.maxAttempts);
      prov.operators.push_back(body::operatorName(body::BodyOperator::Crossover));
      prov.parents.push_back(b->provenance.id);
      prov.origin = "crossover";
    }
    for (auto op : body::mutateBody(child.body, rng, e.body.mutation, e.body.constraints))
      prov.operators.push_back(body::operatorName(op));
    // New or removed sensors/motors need matching input/output neurons.
    if (!(child.body == a.body)) brain::adaptToBody(child.brain, child.body, rng, e.brain.mutation);
  }
  if (brain::mutateBrain(child.brain, rng, e.brain.mutation)) prov.operators.push_back("brain");
  child.provenance = std::move(prov);
  child.name = "robot-" + std::to_string(id);
  return child;
}

Evolver::Evolver(RunStore& store, Executor& executor) : store_(store), executor_(executor) {}

int Evolver::run(int untilGeneration, RunControl* control, const RunCallbacks& callbacks) {
  const Experiment e = store_.experiment();
  const std::uint64_t seed = e.seed;
  ControlScope scope(executor_, control);

  auto evaluate = [&](int generation, std::vector<StoredRobot>& batch) {
    std::vector<robot::Robot> robots;
    robots.reserve(batch.size());
    for (const auto& b : batch) robots.push_back(b.robot);
    std::vector<EvaluationResult> results(batch.size());
    std::function<void(int, int)> progress;
    if (callbacks.onProgress)
      progress = [&](int done, int total) { callbacks.onProgress(generation, done, total); };
    executor_.evaluate(e, seed, robots, results, progress);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      batch[i].result = std::move(results[i]);
      applyLearning(e, batch[i]);
    }
  };

  for (;;) {
    // Every generation starts from what the store holds, so a resumed run and an uninterrupted one take
    // exactly the same path.
    const RunState st = store_.state();
    if (st.generation >= untilGeneration || stopRequested(control)) return st.generation;
    const auto t0 = Clock::now();
    const int generation = st.generation + 1;
    std::vector<StoredRobot> children;
    std::vector<StoredRobot> candidates;
    Rng rng(1);

    if (generation == 0) {
      // Initial population: seed robots first, then random robots, each from its own stream.
      const robot::RandomRobotConfig rc = randomRobotConfig(e);
      for (int i = 0; i < e.ea.mu; ++i) {
        const std::uint64_t id = st.nextRobotId + static_cast<std::uint64_t>(i);
        StoredRobot sr;
        if (static_cast<std::size_t>(i) < e.seedRobots.size()) {
          sr.robot = robot::loadRobot(e.seedRobots[static_cast<std::size_t>(i)]);
          sr.robot.provenance = robot::Provenance{id, {}, 0, {}, "file"};
        } else {
          Rng rr(deriveSeed(seed, id, Purpose::RandomRobot));
          sr.robot = robot::randomRobot(rr, rc);
          sr.robot.provenance = robot::Provenance{id, {}, 0, {}, "random"};
          sr.robot.name = "robot-" + std::to_string(id);
        }
        children.push_back(std::move(sr));
      }
      rng = Rng(deriveSeed(seed, 0, Purpose::Evolver));
    } else {
      rng = Rng::fromStateString(st.rngState);
      const std::vector<StoredRobot> population = store_.population(st.generation);
      if (population.empty())
        throw Error(store_.file().string() + ": generation " + std::to_string(st.generation) +
                    " has no population");
      // Parent selection: the population is ranked best first, so for NSGA-II the rank is the key.
      std::vector<double> key;
      const bool multi = fitness::isMultiObjective(e.fitness);
      for (std::size_t i = 0; i < population.size(); ++i)
        key.push_back(multi ? -static_cast<double>(i) : selectionFitness(population[i].result));
      const bool crossover = e.ea.evolveBody && e.ea.crossoverProbability > 0.0;
      const std::vector<int> parents = binaryTournament(key, e.ea.lambda, rng);
      const std::vector<int> partners =
          crossover ? binaryTournament(key, e.ea.lambda, rng) : std::vector<int>{};
      for (int k = 0; k < e.ea.lambda; ++k) {
        const std::uint64_t id = st.nextRobotId + static_cast<std::uint64_t>(k);
        const auto& a = population[static_cast<std::size_t>(parents[static_cast<std::size_t>(k)])].robot;
        const robot::Robot* b =
            crossover ? &population[static_cast<std::size_t>(partners[static_cast<std::size_t>(k)])].robot
                      : nullptr;
        StoredRobot sr;
        sr.robot = makeChild(e, seed, id, generation, a, b);
        children.push_back(std::move(sr));
      }
      if (e.ea.plus) candidates = population;
    }

    evaluate(generation, children);
    if (stopRequested(control)) return st.generation;  // unfinished generation: discarded

    // Survivors: (μ+λ) ranks parents and children together, (μ,λ) only the children.
    candidates.insert(candidates.end(), children.begin(), children.end());
    const std::vector<int> order = rankCandidates(e, candidates, e.ea.mu);
    std::vector<StoredRobot> next;
    next.reserve(order.size());
    for (int i : order) next.push_back(candidates[static_cast<std::size_t>(i)]);

    GenerationStats stats = populationStats(next, generation, e.ea.mu);
    stats.evaluations = static_cast<int>(children.size());
    stats.invalid = static_cast<int>(std::count_if(children.begin(), children.end(),
                                                   [](const StoredRobot& c) { return !c.result.valid; }));
    stats.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const RunState nextState = makeState(generation, next, rng, st.nextRobotId + children.size());
    store_.commitGeneration(children, stats, nextState);
    if (callbacks.onGeneration) callbacks.onGeneration(stats, next);
  }
}

}  // namespace recolab::evolution
