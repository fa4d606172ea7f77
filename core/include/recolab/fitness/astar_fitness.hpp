// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The A*-based fitness (thesis Algorithm 2, Eqs. 4.1–4.6; SPEC §5.3) and its improved variant with
/// replanning (SPEC §5.4). Exposed so tests and tools can inspect the planned route; normally created by
/// makeFitness("astar" | "astar-replan"). docs/fitness.md explains every term and its normalisation.
///
/// f = f_a + f_g + f_gt + f_d + f_t, each term but f_g clamped to [0, 10], at most 90:
///  - f_a  = (100 − w·D)/10: path tracking. D is the MEAN distance (in cm) between the real robot and the
///           imaginary robot that drives the A* route, over the control steps before the goal was reached;
///           w is trackingWeight. So f_a = 10 for perfect tracking and 0 once the robot is on average
///           1 m / w away from where the route says it should be (the thesis's raw Σd over 100 s would
///           leave the term at 0 for almost every robot).
///  - f_g  = 50 if the goal was reached, else 0.
///  - f_gt = (T − t)/(T/10) with t the time the goal was reached, else 0.
///  - f_d  = 5(2a − d_f)/a, a = arena width, d_f = final distance to the goal (0 when reached): the
///           straight-line distance, or with AStarOptions::distance Route the A* route's length from the
///           final position (falling back to the straight line if no route is found from there), or with
///           Closest the shortest such route length of the evaluation: sampled every
///           kClosestSampleInterval s of simulated time and at the end.
///  - f_t  = (100 − S)/10, S = PERCENTAGE of those control steps in which the robot moved slower than
///           stationarySpeed. So f_t = 10 for a robot that never stops and 0 for one that never moves.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "recolab/fitness/fitness.hpp"
#include "recolab/planning/astar.hpp"

namespace recolab::fitness {

/// Names of the five terms, in Score::terms order.
inline constexpr const char* kTermTracking = "f_a";
inline constexpr const char* kTermGoal = "f_g";
inline constexpr const char* kTermGoalTime = "f_gt";
inline constexpr const char* kTermDistance = "f_d";
inline constexpr const char* kTermStationary = "f_t";

/// Term scales of Eqs. 4.2–4.6.
inline constexpr double kTermMax = 10.0;    ///< every term but f_g spans [0, 10]
inline constexpr double kGoalBonus = 50.0;  ///< f_g
inline constexpr double kTermBase = 100.0;  ///< the "100 −" in f_a and f_t
inline constexpr double kCentimetresPerMetre = 100.0;

/// Simulated seconds between the samples of FinalDistance::Closest (a replanning fitness replans on its own
/// schedule; a sample that falls on a replan reuses that route).
inline constexpr double kClosestSampleInterval = 1.0;

struct AStarOptions {
  double cellSize = planning::kDefaultCellSize;  ///< m
  int maxParts = 15;                             ///< more parts → 0 (precheck); <= 0: no limit
  double stationarySpeed = 0.01;                 ///< m/s
  double trackingWeight = 1.0;                   ///< w in f_a
  double replanInterval = 0.0;  ///< s between replans from the robot's cell; <= 0: never replan
  FinalDistance distance = FinalDistance::Straight;  ///< d_f (FitnessConfig::finalDistance)
};

class AStarFitness final : public FitnessFunction {
 public:
  /// Plans the route from context.start to context.goal at once (so precheck() can answer). Throws Error
  /// if the context has no arena or no positive evaluation length.
  AStarFitness(const FitnessContext& context, const AStarOptions& options);
  AStarFitness(const AStarFitness&) = delete;
  AStarFitness& operator=(const AStarFitness&) = delete;

  std::optional<Score> precheck() const override;
  std::string precheckReason() const override { return precheckReason_; }
  void beginAt(double t, double x, double y) override;
  bool observePose(double t, double x, double y) override;
  Score score() const override;

  /// The initial A* search (cells, points, length), from the start pose's cell to the goal's cell.
  const planning::PlanResult& plan() const { return plan_; }
  /// The route the imaginary robot currently drives (changes on replanning).
  const planning::Polyline& route() const { return route_; }
  /// Replans that produced a new route so far.
  int replans() const { return replans_; }
  /// D and S as defined above (cm, %), over the steps observed so far.
  double meanTrackingCm() const;
  double stationaryPercent() const;
  /// The distance left from (x, y) as f_d measures it, m: the straight line, or (Route, Closest) the A*
  /// route's length.
  double finalDistanceFrom(double x, double y) const;
  /// d_f of a robot that has not reached the goal, over the steps observed so far, m.
  double finalDistance() const;

 private:
  /// True when a new route was planned (route_ then starts at (x, y)).
  bool replanFrom(double x, double y);
  /// A* from the open cell nearest (x, y) to the goal's cell (the planner's buffers are scratch space).
  planning::PlanResult planFrom(double x, double y) const;

  FitnessContext context_;
  AStarOptions options_;
  std::unique_ptr<planning::OccupancyGrid> grid_;
  std::unique_ptr<planning::PathPlanner> planner_;
  planning::PlanResult plan_;
  planning::Polyline route_;
  std::string precheckReason_;

  // Per-evaluation state, reset by beginAt().
  double t0_ = 0.0, lastT_ = 0.0, lastX_ = 0.0, lastY_ = 0.0, lastReplan_ = 0.0, lastSample_ = 0.0;
  double closest_ = 0.0;      ///< FinalDistance::Closest: the shortest sampled distance so far, m
  double along_ = 0.0;        ///< m the imaginary robot has driven along route_
  double sumDistance_ = 0.0;  ///< Σd, m
  int steps_ = 0;             ///< tracked control steps
  int stationary_ = 0;        ///< s
  int replans_ = 0;
  bool reached_ = false;
  double reachTime_ = -1.0;
};

}  // namespace recolab::fitness
