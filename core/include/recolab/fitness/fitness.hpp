// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Fitness functions: small observers of an evaluation, chosen by name from a registry (SPEC §5).
/// Adding one is one file in core/src/fitness plus its test, and its entry in the list in fitness.cpp
/// (recolab/common/registry.hpp explains how).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/range.hpp"
#include "recolab/common/registry.hpp"
#include "recolab/common/words.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::fitness {

/// The values of FitnessConfig::finalDistance.
inline constexpr const char* kFinalDistanceStraight = "straight";
inline constexpr const char* kFinalDistanceRoute = "route";
inline constexpr const char* kFinalDistanceClosest = "closest";

/// How d_f in f_d is measured (FitnessConfig::finalDistance).
enum class FinalDistance {
  Straight,  ///< "straight": the straight line from the final position (Eq. 4.5)
  Route,     ///< "route": the A* route's length from the final position
  Closest,   ///< "closest": the shortest A* route length from any sampled position, the final one included
};
/// Its words (common/words.hpp), in the order the parameter editor offers them.
inline constexpr EnumWord<FinalDistance> kFinalDistanceWords[] = {
    {FinalDistance::Straight, kFinalDistanceStraight},
    {FinalDistance::Route, kFinalDistanceRoute},
    {FinalDistance::Closest, kFinalDistanceClosest}};

/// Fitness settings, part of the experiment file ("fitness": {...}).
struct FitnessConfig {
  std::string name = "distance";  ///< distance | goal | astar | astar-replan | nsga2
  int trials = 1;                 ///< TR: trials per robot (different noise seeds); the best counts
  double cellSize = 0.05;         ///< A* grid cell, m
  int maxParts = 15;              ///< astar: robots with more parts score 0 (astar-replan: no limit)
  double stationarySpeed = 0.01;  ///< m/s: slower than this in a control step counts as stationary
  double trackingWeight = 1.0;    ///< weight of the path-tracking term (astar-replan default 2.0)
  double replanInterval = 1.0;    ///< s between A* replans (astar-replan)
  /// astar, astar-replan: how d_f in f_d is measured. "straight": the straight-line distance from the
  /// core to the goal (Eq. 4.5 as the thesis has it). "route": the length of the A* route from the core's
  /// final cell to the goal, around the obstacles, so that ending at the near side of a wall scores less
  /// than ending past its end. "closest": the shortest such route length over the evaluation (sampled
  /// every second and at the end), so that a robot that came close and walked on is not scored by where
  /// it ended.
  std::string finalDistance = kFinalDistanceStraight;
  /// goal: true, the evaluation ends on reaching the goal with fitness 10 (SPEC §5.2); false, it runs its
  /// whole time and scores 10·(1 − d_final/d_start) at the end, the goal counting as reached if the core
  /// came within its radius at any time (what Table XV's best of 9.98 with 100 % success suggests).
  bool stopAtGoal = true;
  /// nsga2: which terms to maximise (names as in Score::terms), e.g. {"f_a","f_d","f_t"}.
  std::vector<std::string> objectives{"f_a", "f_d", "f_t"};
  /// nsga2: which scalar fitness is reported for plots ("astar" terms are computed underneath).
  std::string base = "astar";
  bool operator==(const FitnessConfig&) const = default;
};
/// The range of every number of the "fitness" object, stated once: fitnessConfigFromJson() checks them and
/// the experiment's parameter table (evolution/parameters.hpp), whence the workbench's hints and
/// docs/parameters.md, states them. A cell size or replan interval is a finite number above 0.
namespace ranges {
using sim::ranges::kUnbounded;
inline constexpr ValueRange kTrials{1.0, 1e6};
inline constexpr ValueRange kCellSize{0.0, kUnbounded, true, true};  ///< m
inline constexpr ValueRange kMaxParts{1.0, 1e6};
inline constexpr ValueRange kStationarySpeed{0.0, 1e3};  ///< m/s
inline constexpr ValueRange kTrackingWeight{0.0, 1e6};
inline constexpr ValueRange kReplanInterval{0.0, kUnbounded, true, true};  ///< s
}  // namespace ranges

Json toJson(const FitnessConfig& c);
/// Throws FieldError on unknown names, trials < 1, cellSize <= 0, unknown objectives, unknown fields.
/// Absent fields take the defaults of defaultFitnessConfig(name) (so astar-replan gets trackingWeight 2).
FitnessConfig fitnessConfigFromJson(const JsonCursor& c);

/// The defaults for one fitness: FitnessConfig{} with `name`, and the trackingWeight of its entry (of its
/// base's for a multi-objective fitness): kReplanTrackingWeight for "astar-replan" (or "nsga2" over it).
FitnessConfig defaultFitnessConfig(const std::string& name);
/// Tracking weight of the improved A* fitness (thesis §4.4: "a larger weight on path tracking").
inline constexpr double kReplanTrackingWeight = 2.0;

/// Names of the terms a fitness reports in Score::terms ("astar": f_a, f_g, f_gt, f_d, f_t; "distance":
/// distance; "goal": goal; "nsga2": those of its base). Empty for unknown names.
std::vector<std::string> termNames(const std::string& fitnessName);

/// What a fitness function knows about the evaluation it observes.
struct FitnessContext {
  const arena::Arena* arena = nullptr;
  arena::Goal goal;            ///< unused by "distance"
  arena::Pose2 start;          ///< the start pose of this evaluation
  int parts = 0;               ///< body part count
  double footprintRadius = 0;  ///< m, for obstacle inflation
  double seconds = 0;          ///< evaluation length T, s
  double controlPeriod = 0;    ///< s between observe() calls
};

/// The result of one evaluation: the scalar fitness, its named terms (for plots and NSGA-II), and whether
/// the goal was reached (and when).
struct Score {
  double fitness = 0.0;
  std::vector<std::pair<std::string, double>> terms;
  bool reachedGoal = false;
  double reachTime = -1.0;  ///< s, or -1
  bool operator==(const Score&) const = default;
  /// The value of a term, or `fallback`.
  double term(const std::string& name, double fallback = 0.0) const;
};

/// One evaluation's fitness observer. begin() is called after reset, observe() after every control step;
/// returning false from observe() ends the evaluation early (e.g. goal reached).
///
/// The scoring logic only needs the core's planar position over time, so it lives in beginAt() and
/// observePose(), which begin()/observe() feed from Simulation::time() and corePose(). Tests and replays
/// drive those two directly with scripted (t, x, y) samples. begin()/beginAt() reset all state, so one
/// object can score several trials in turn.
class FitnessFunction : public sim::StepObserver {
 public:
  void begin(const sim::Simulation& sim) override;
  bool observe(const sim::Simulation& sim) override;
  /// Starts an evaluation at time `t` (s) with the core at (x, y) (m).
  virtual void beginAt(double t, double x, double y) = 0;
  /// One control step: the core is at (x, y) at time `t`. Returns false to end the evaluation early.
  virtual bool observePose(double t, double x, double y) = 0;

  /// Score computed before simulating, if the function can decide without it (e.g. A*: too many parts or no
  /// path → 0). Then the evaluation is skipped.
  virtual std::optional<Score> precheck() const { return std::nullopt; }
  /// Why precheck() decided (e.g. "more than 15 parts", "no A* path: ..."); empty if it did not.
  virtual std::string precheckReason() const { return {}; }
  /// Score after the evaluation (or after it ended early).
  virtual Score score() const = 0;
};

/// Creates the fitness function named in `config` for one evaluation; throws Error for unknown names or a
/// context it cannot use (e.g. a goal-based fitness without a goal).
std::unique_ptr<FitnessFunction> makeFitness(const FitnessConfig& config, const FitnessContext& context);

/// One fitness function's entry in the registry: its name, what it rewards, and the properties the rest of
/// ReCoLab asks about it (the registry tests check each against what makeFitness does).
struct FitnessInfo {
  std::string name;
  std::string summary;  ///< what it rewards, one line (the parameter reference and the workbench show it)
  /// The names of its Score::terms, in order; empty for a multi-objective fitness (its base's terms).
  std::vector<std::string> terms;
  /// makeFitness throws without a goal (radius > 0), and experiments must name one. A multi-objective
  /// fitness needs one when its base does (see needsGoal(const FitnessConfig&)).
  bool needsGoal = false;
  /// Selects with NSGA-II on FitnessConfig::objectives (terms of FitnessConfig::base, which scores) rather
  /// than by the scalar fitness. Such a fitness cannot be another's base.
  bool multiObjective = false;
  /// The default of FitnessConfig::trackingWeight when this fitness scores (kReplanTrackingWeight for
  /// astar-replan).
  double trackingWeight = 1.0;
  std::unique_ptr<FitnessFunction> (*make)(const FitnessConfig&, const FitnessContext&) = nullptr;
};
/// Every fitness function, in the order users are offered them (distance, goal, astar, astar-replan, nsga2).
const Registry<FitnessInfo>& fitnessRegistry();

/// Names of all registered fitness functions.
std::vector<std::string> fitnessNames();

/// True if this fitness selects with NSGA-II (multi-objective) rather than by the scalar fitness.
bool isMultiObjective(const FitnessConfig& config);
/// The fitness whose terms are computed: the base of a multi-objective fitness, else the fitness itself.
const std::string& scoredFitnessName(const FitnessConfig& config);
/// True if this fitness needs a goal: its entry's needsGoal (its base's for a multi-objective fitness).
/// False for unknown names (they are reported as unknown instead).
bool needsGoal(const FitnessConfig& config);

/// The NSGA-II objective vector of a score: config.objectives looked up in score.terms (0 if missing).
std::vector<double> objectiveValues(const FitnessConfig& config, const Score& score);

}  // namespace recolab::fitness
