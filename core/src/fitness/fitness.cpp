// SPDX-License-Identifier: GPL-3.0-or-later
// The fitness registry, the configuration's JSON form, and the two simple fitness functions (distance from
// the start, basic goal fitness) plus the NSGA-II wrapper. The A* fitness lives in astar_fitness.cpp.

#include "recolab/fitness/fitness.hpp"

#include <algorithm>
#include <cmath>
#include <set>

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

void requireGoal(const FitnessContext& context, const std::string& name) {
  if (!(context.goal.radius > 0.0))
    throw Error("fitness '" + name + "': needs a goal with a positive radius");
}

AStarOptions astarOptions(const FitnessConfig& c, bool replan) {
  AStarOptions o;
  o.cellSize = c.cellSize;
  o.maxParts = replan ? 0 : c.maxParts;  // the improved variant does not discard large robots
  o.stationarySpeed = c.stationarySpeed;
  o.trackingWeight = c.trackingWeight;
  o.replanInterval = replan ? c.replanInterval : 0.0;
  o.routeDistance = c.finalDistance == kFinalDistanceRoute;
  return o;
}

// The registry: adding a fitness is one entry here plus its class.
struct Entry {
  const char* name;
  std::vector<std::string> terms;
  std::unique_ptr<FitnessFunction> (*make)(const FitnessConfig&, const FitnessContext&);
};

std::unique_ptr<FitnessFunction> makeByName(const std::string& name, const FitnessConfig& c,
                                            const FitnessContext& x);

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {"distance",
       {"distance"},
       [](const FitnessConfig&, const FitnessContext&) -> std::unique_ptr<FitnessFunction> {
         return std::make_unique<DistanceFitness>();
       }},
      {"goal",
       {"goal"},
       [](const FitnessConfig& c, const FitnessContext& x) -> std::unique_ptr<FitnessFunction> {
         requireGoal(x, "goal");
         return std::make_unique<GoalFitness>(x.goal, c.stopAtGoal);
       }},
      {"astar",
       {kTermTracking, kTermGoal, kTermGoalTime, kTermDistance, kTermStationary},
       [](const FitnessConfig& c, const FitnessContext& x) -> std::unique_ptr<FitnessFunction> {
         return std::make_unique<AStarFitness>(x, astarOptions(c, false));
       }},
      {"astar-replan",
       {kTermTracking, kTermGoal, kTermGoalTime, kTermDistance, kTermStationary},
       [](const FitnessConfig& c, const FitnessContext& x) -> std::unique_ptr<FitnessFunction> {
         return std::make_unique<AStarFitness>(x, astarOptions(c, true));
       }},
      {"nsga2",
       {},
       [](const FitnessConfig& c, const FitnessContext& x) -> std::unique_ptr<FitnessFunction> {
         if (c.base == "nsga2") throw Error("fitness 'nsga2': the base fitness cannot be nsga2 itself");
         return std::make_unique<Nsga2Fitness>(makeByName(c.base, c, x));
       }},
  };
  return entries;
}

const Entry* find(const std::string& name) {
  for (const auto& e : registry())
    if (name == e.name) return &e;
  return nullptr;
}

std::string knownNames() {
  std::string s;
  for (const auto& e : registry()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

std::unique_ptr<FitnessFunction> makeByName(const std::string& name, const FitnessConfig& c,
                                            const FitnessContext& x) {
  const Entry* e = find(name);
  if (!e) throw Error("unknown fitness '" + name + "' (known: " + knownNames() + ")");
  return e->make(c, x);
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

std::vector<std::string> fitnessNames() {
  std::vector<std::string> names;
  for (const auto& e : registry()) names.emplace_back(e.name);
  return names;
}

std::vector<std::string> termNames(const std::string& fitnessName) {
  const Entry* e = find(fitnessName);
  if (!e) return {};
  return e->terms;
}

bool isMultiObjective(const FitnessConfig& config) {
  return config.name == "nsga2";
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
  if (name == "astar-replan") c.trackingWeight = kReplanTrackingWeight;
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
  if (!find(name)) c["name"].fail("unknown fitness '" + name + "' (known: " + knownNames() + ")");
  FitnessConfig f = defaultFitnessConfig(name);
  f.base = c.getString("base", f.base);
  if (!find(f.base) || f.base == "nsga2") {
    c["base"].fail("unknown base fitness '" + f.base + "' (known: distance, goal, astar, astar-replan)");
  }
  if (name == "nsga2" && f.base == "astar-replan") f.trackingWeight = kReplanTrackingWeight;

  f.trials = static_cast<int>(c.getIntIn("trials", f.trials, 1, 1'000'000));
  f.cellSize = c.getDouble("cellSize", f.cellSize);
  if (!(f.cellSize > 0.0) || !std::isfinite(f.cellSize))
    c["cellSize"].fail("must be greater than 0 (metres)");
  f.maxParts = static_cast<int>(c.getIntIn("maxParts", f.maxParts, 1, 1'000'000));
  f.stationarySpeed = c.getDoubleIn("stationarySpeed", f.stationarySpeed, 0.0, 1e3);
  f.trackingWeight = c.getDoubleIn("trackingWeight", f.trackingWeight, 0.0, 1e6);
  f.stopAtGoal = c.getBool("stopAtGoal", f.stopAtGoal);
  f.replanInterval = c.getDouble("replanInterval", f.replanInterval);
  if (!(f.replanInterval > 0.0) || !std::isfinite(f.replanInterval))
    c["replanInterval"].fail("must be greater than 0 (seconds)");
  f.finalDistance = c.getString("finalDistance", f.finalDistance);
  if (f.finalDistance != kFinalDistanceStraight && f.finalDistance != kFinalDistanceRoute)
    c["finalDistance"].fail("unknown final distance '" + f.finalDistance +
                            "' (known: " + kFinalDistanceStraight + ", " + kFinalDistanceRoute + ")");

  if (auto o = c.optional("objectives")) {
    o->requireArray();
    f.objectives.clear();
    for (std::size_t i = 0; i < o->size(); ++i) f.objectives.push_back(o->at(i).getString());
  }
  if (name == "nsga2") {
    const auto terms = termNames(f.base);
    std::string known;
    for (const auto& t : terms) known += (known.empty() ? "" : ", ") + t;
    if (f.objectives.empty())
      c["objectives"].fail("nsga2 needs at least one objective (terms of '" + f.base + "': " + known + ")");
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
