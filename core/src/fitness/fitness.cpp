// SPDX-License-Identifier: GPL-3.0-or-later
// The fitness registry, the configuration's JSON form, and the two simple fitness functions (distance from
// the start, basic goal fitness) plus the NSGA-II wrapper. The A* fitness lives in astar_fitness.cpp.

#include "recolab/fitness/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "recolab/common/registry.hpp"
#include "recolab/common/text.hpp"
#include "recolab/fitness/astar_fitness.hpp"

namespace recolab::fitness {

namespace {

constexpr double kGoalFitnessMax = 10.0;  ///< basic goal fitness: 10 = reached

/// SPEC §5.1: Euclidean distance of the core from where it started, at the end, m.
class DistanceFitness final : public FitnessFunction {
 public:
  void beginAt(double, double x, double y) override {
    startX_ = lastX_ = x;
    startY_ = lastY_ = y;
  }
  bool observePose(double, double x, double y) override {
    lastX_ = x;
    lastY_ = y;
    return true;
  }
  Score score() const override {
    Score s;
    s.fitness = std::hypot(lastX_ - startX_, lastY_ - startY_);
    s.terms = {{"distance", s.fitness}};
    return s;
  }

 private:
  double startX_ = 0, startY_ = 0, lastX_ = 0, lastY_ = 0;
};

/// SPEC §5.2: 10·(1 − d_final/d_start) clamped to [0, 10]; 10 and stop once within the goal radius (or,
/// without `stop`, the formula at the end whether or not the goal was passed on the way).
class GoalFitness final : public FitnessFunction {
 public:
  GoalFitness(const arena::Goal& goal, bool stop) : goal_(goal), stop_(stop) {}
  void beginAt(double t, double x, double y) override {
    t0_ = t;
    startDistance_ = lastDistance_ = distance(x, y);
    reached_ = false;
    reachTime_ = -1.0;
  }
  bool observePose(double t, double x, double y) override {
    if (reached_ && stop_) return false;
    lastDistance_ = distance(x, y);
    if (!reached_ && lastDistance_ <= goal_.radius) {
      reached_ = true;
      reachTime_ = t - t0_;
      return !stop_;
    }
    return true;
  }
  Score score() const override {
    Score s;
    if (reached_ && stop_) {
      s.fitness = kGoalFitnessMax;
    } else if (startDistance_ > 0.0) {
      s.fitness = std::clamp(kGoalFitnessMax * (1.0 - lastDistance_ / startDistance_), 0.0, kGoalFitnessMax);
    }
    s.terms = {{"goal", s.fitness}};
    s.reachedGoal = reached_;
    s.reachTime = reachTime_;
    return s;
  }

 private:
  double distance(double x, double y) const { return std::hypot(x - goal_.x, y - goal_.y); }
  arena::Goal goal_;
  bool stop_ = true;
  double t0_ = 0, startDistance_ = 0, lastDistance_ = 0;
  bool reached_ = false;
  double reachTime_ = -1.0;
};

/// SPEC §5.5: scores with the base fitness; the evolver selects on its terms with NSGA-II.
class Nsga2Fitness final : public FitnessFunction {
 public:
  explicit Nsga2Fitness(std::unique_ptr<FitnessFunction> base) : base_(std::move(base)) {}
  std::optional<Score> precheck() const override { return base_->precheck(); }
  std::string precheckReason() const override { return base_->precheckReason(); }
  void beginAt(double t, double x, double y) override { base_->beginAt(t, x, y); }
  bool observePose(double t, double x, double y) override { return base_->observePose(t, x, y); }
  Score score() const override { return base_->score(); }

 private:
  std::unique_ptr<FitnessFunction> base_;
};

AStarOptions astarOptions(const FitnessConfig& c, bool replan) {
  AStarOptions o;
  o.cellSize = c.cellSize;
  o.maxParts = replan ? 0 : c.maxParts;  // the improved variant does not discard large robots
  o.stationarySpeed = c.stationarySpeed;
  o.trackingWeight = c.trackingWeight;
  o.replanInterval = replan ? c.replanInterval : 0.0;
  o.distance = fromWord(kFinalDistanceWords, c.finalDistance).value_or(FinalDistance::Straight);
  return o;
}

std::unique_ptr<FitnessFunction> makeByName(const std::string& name, const FitnessConfig& c,
                                            const FitnessContext& x);

std::unique_ptr<FitnessFunction> makeDistance(const FitnessConfig&, const FitnessContext&) {
  return std::make_unique<DistanceFitness>();
}
std::unique_ptr<FitnessFunction> makeGoal(const FitnessConfig& c, const FitnessContext& x) {
  return std::make_unique<GoalFitness>(x.goal, c.stopAtGoal);
}
std::unique_ptr<FitnessFunction> makeAstar(const FitnessConfig& c, const FitnessContext& x) {
  return std::make_unique<AStarFitness>(x, astarOptions(c, false));
}
std::unique_ptr<FitnessFunction> makeAstarReplan(const FitnessConfig& c, const FitnessContext& x) {
  return std::make_unique<AStarFitness>(x, astarOptions(c, true));
}
std::unique_ptr<FitnessFunction> makeNsga2(const FitnessConfig& c, const FitnessContext& x) {
  if (fitnessRegistry().get(c.base).multiObjective)
    throw Error("fitness '" + c.name + "': the base fitness cannot be " + c.base + " itself");
  return std::make_unique<Nsga2Fitness>(makeByName(c.base, c, x));
}

std::vector<std::string> astarTerms() {
  return {kTermTracking, kTermGoal, kTermGoalTime, kTermDistance, kTermStationary};
}

// A fitness that scores with the entry `name` (the base of a multi-objective one); throws if it needs a
// goal and has none, so FitnessInfo::needsGoal is what makeFitness enforces.
std::unique_ptr<FitnessFunction> makeByName(const std::string& name, const FitnessConfig& c,
                                            const FitnessContext& x) {
  const FitnessInfo e = fitnessRegistry().get(name);
  if (e.needsGoal && !(x.goal.radius > 0.0))
    throw Error("fitness '" + name + "': needs a goal with a positive radius");
  return e.make(c, x);
}

// "(known: distance, goal, astar, astar-replan)": the fitnesses that can be a base.
std::string knownBases() {
  return Registry<FitnessInfo>::join(
      fitnessRegistry().names([](const FitnessInfo& e) { return !e.multiObjective; }));
}

}  // namespace

void FitnessFunction::begin(const sim::Simulation& sim) {
  const sim::CorePose p = sim.corePose();
  beginAt(sim.time(), p.x, p.y);
}

bool FitnessFunction::observe(const sim::Simulation& sim) {
  const sim::CorePose p = sim.corePose();
  return observePose(sim.time(), p.x, p.y);
}

double Score::term(const std::string& name, double fallback) const {
  for (const auto& [n, v] : terms)
    if (n == name) return v;
  return fallback;
}

// The registry: adding a fitness is its file, its test and one entry here (recolab/common/registry.hpp).
const Registry<FitnessInfo>& fitnessRegistry() {
  // {name, summary, terms, needsGoal, multiObjective, trackingWeight, make}
  static const Registry<FitnessInfo> registry(
      "fitness",
      {
          {"distance", "how far the core moves", {"distance"}, false, false, 1.0, makeDistance},
          {"goal", "reaching the goal", {"goal"}, true, false, 1.0, makeGoal},
          {"astar", "following the A* path to the goal", astarTerms(), true, false, 1.0, makeAstar},
          {"astar-replan", "astar, replanned as it goes", astarTerms(), true, false, kReplanTrackingWeight,
           makeAstarReplan},
          {"nsga2", "several terms at once (NSGA-II)", {}, false, true, 1.0, makeNsga2},
      });
  return registry;
}

std::vector<std::string> fitnessNames() {
  return fitnessRegistry().names();
}

std::vector<std::string> termNames(const std::string& fitnessName) {
  const auto e = fitnessRegistry().find(fitnessName);
  if (!e) return {};
  return e->terms;
}

bool isMultiObjective(const FitnessConfig& config) {
  const auto e = fitnessRegistry().find(config.name);
  return e && e->multiObjective;
}

const std::string& scoredFitnessName(const FitnessConfig& config) {
  return isMultiObjective(config) ? config.base : config.name;
}

bool needsGoal(const FitnessConfig& config) {
  const auto e = fitnessRegistry().find(scoredFitnessName(config));
  return e && e->needsGoal;
}

std::vector<double> objectiveValues(const FitnessConfig& config, const Score& score) {
  std::vector<double> v;
  v.reserve(config.objectives.size());
  for (const auto& name : config.objectives) v.push_back(score.term(name, 0.0));
  return v;
}

std::unique_ptr<FitnessFunction> makeFitness(const FitnessConfig& config, const FitnessContext& context) {
  return makeByName(config.name, config, context);
}

FitnessConfig defaultFitnessConfig(const std::string& name) {
  FitnessConfig c;
  c.name = name;
  if (const auto e = fitnessRegistry().find(scoredFitnessName(c))) c.trackingWeight = e->trackingWeight;
  return c;
}

Json toJson(const FitnessConfig& c) {
  return {{"name", c.name},
          {"trials", c.trials},
          {"cellSize", c.cellSize},
          {"maxParts", c.maxParts},
          {"stationarySpeed", c.stationarySpeed},
          {"trackingWeight", c.trackingWeight},
          {"replanInterval", c.replanInterval},
          {"objectives", c.objectives},
          {"base", c.base},
          {"stopAtGoal", c.stopAtGoal},
          {"finalDistance", c.finalDistance}};
}

FitnessConfig fitnessConfigFromJson(const JsonCursor& c) {
  c.requireObject();
  // Unknown keys (typos) are reported, with the nearest known key, when the experiment file is read as a
  // document (JsonCursor::checkUnknownKeys): every key below is asked for whatever the fitness.
  const std::string name = c.getString("name", "distance");
  if (!fitnessRegistry().contains(name)) c["name"].fail(fitnessRegistry().unknown(name));
  FitnessConfig f = defaultFitnessConfig(name);
  f.base = c.getString("base", f.base);
  const auto base = fitnessRegistry().find(f.base);
  if (!base || base->multiObjective)
    c["base"].fail("unknown base fitness '" + f.base + "' (known: " + knownBases() + ")");
  const bool multi = isMultiObjective(f);
  if (multi) f.trackingWeight = base->trackingWeight;

  f.trials = static_cast<int>(c.getIntIn("trials", f.trials, ranges::kTrials));
  f.cellSize = c.getDoubleIn("cellSize", f.cellSize, ranges::kCellSize, "m");
  f.maxParts = static_cast<int>(c.getIntIn("maxParts", f.maxParts, ranges::kMaxParts));
  f.stationarySpeed = c.getDoubleIn("stationarySpeed", f.stationarySpeed, ranges::kStationarySpeed, "m/s");
  f.trackingWeight = c.getDoubleIn("trackingWeight", f.trackingWeight, ranges::kTrackingWeight);
  f.stopAtGoal = c.getBool("stopAtGoal", f.stopAtGoal);
  f.replanInterval = c.getDoubleIn("replanInterval", f.replanInterval, ranges::kReplanInterval, "s");
  f.finalDistance = c.getString("finalDistance", f.finalDistance);
  if (!fromWord(kFinalDistanceWords, f.finalDistance))
    c["finalDistance"].fail("unknown final distance '" + f.finalDistance +
                            "' (known: " + wordList(kFinalDistanceWords) + ")");

  if (auto o = c.optional("objectives")) {
    o->requireArray();
    f.objectives.clear();
    for (std::size_t i = 0; i < o->size(); ++i) f.objectives.push_back(o->at(i).getString());
  }
  if (multi) {
    const auto terms = termNames(f.base);
    std::string known;
    for (const auto& t : terms) known += (known.empty() ? "" : ", ") + t;
    if (f.objectives.empty())
      c["objectives"].fail(name + " needs at least one objective (terms of '" + f.base + "': " + known + ")");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < f.objectives.size(); ++i) {
      const std::string& obj = f.objectives[i];
      const auto where = c.has("objectives") ? c["objectives"].at(i) : c;
      if (std::find(terms.begin(), terms.end(), obj) == terms.end())
        where.fail("unknown objective '" + obj + "' for base fitness '" + f.base + "' (known: " + known +
                   ")");
      if (!seen.insert(obj).second) where.fail("objective '" + obj + "' is listed twice");
    }
  }
  return f;
}

}  // namespace recolab::fitness
