// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/fitness/astar_fitness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace recolab::fitness {

namespace {

double clampTerm(double v) {
  return std::clamp(v, 0.0, kTermMax);
}

// Slack when comparing times that are sums of control periods (1.0 s must count as 1.0 s).
constexpr double kTimeEps = 1e-9;

}  // namespace

AStarFitness::AStarFitness(const FitnessContext& context, const AStarOptions& options)
    : context_(context), options_(options) {
  if (!context.arena) throw Error("fitness 'astar': needs an arena");
  if (!(context.seconds > 0.0)) throw Error("fitness 'astar': needs a positive evaluation length");
  if (!(context.goal.radius > 0.0)) throw Error("fitness 'astar': needs a goal");
  if (options.maxParts > 0 && context.parts > options.maxParts) {
    precheckReason_ = "the robot has " + std::to_string(context.parts) + " parts, more than the limit of " +
                      std::to_string(options.maxParts);
    return;  // decided: no need to plan
  }
  grid_ = std::make_unique<planning::OccupancyGrid>(
      planning::OccupancyGrid::fromArena(*context.arena, options.cellSize, context.footprintRadius));
  planner_ = std::make_unique<planning::PathPlanner>(*grid_);
  const planning::Point2 start{context.start.x, context.start.y}, goal{context.goal.x, context.goal.y};
  auto clampedCell = [&](planning::Point2 p) {
    planning::Cell c = grid_->cellAt(p.x, p.y);
    c.col = std::clamp(c.col, 0, grid_->cols() - 1);
    c.row = std::clamp(c.row, 0, grid_->rows() - 1);
    return c;
  };
  plan_ = planner_->plan(clampedCell(start), clampedCell(goal));
  if (!plan_.found) {
    precheckReason_ = "no A* path: " + plan_.reason;
    return;
  }
  route_ = planning::Polyline(planning::routeOf(plan_, start, goal));
}

std::optional<Score> AStarFitness::precheck() const {
  if (precheckReason_.empty()) return std::nullopt;
  Score s;
  s.terms = {{kTermTracking, 0.0},
             {kTermGoal, 0.0},
             {kTermGoalTime, 0.0},
             {kTermDistance, 0.0},
             {kTermStationary, 0.0}};
  return s;
}

void AStarFitness::beginAt(double t, double x, double y) {
  t0_ = lastT_ = lastReplan_ = lastSample_ = t;
  closest_ = std::numeric_limits<double>::infinity();
  lastX_ = x;
  lastY_ = y;
  along_ = sumDistance_ = 0.0;
  steps_ = stationary_ = replans_ = 0;
  reached_ = false;
  reachTime_ = -1.0;
  if (plan_.found) {
    // The imaginary robot starts where the real one does (the core may settle a little off the nominal
    // start pose); the rest of the route is the plan's.
    route_ = planning::Polyline(planning::routeOf(plan_, {x, y}, {context_.goal.x, context_.goal.y}));
  }
}

bool AStarFitness::observePose(double t, double x, double y) {
  // Nothing left to learn once the goal is reached or a precheck has decided the score.
  if (reached_ || !precheckReason_.empty()) return false;
  const double moved = std::hypot(x - lastX_, y - lastY_);
  double dt = t - lastT_;
  if (!(dt > 0.0)) dt = context_.controlPeriod;
  lastT_ = t;
  lastX_ = x;
  lastY_ = y;

  // Goal reached: f_g and f_gt are decided, the evaluation stops (Algorithm 2 line 14).
  if (std::hypot(x - context_.goal.x, y - context_.goal.y) <= context_.goal.radius) {
    reached_ = true;
    reachTime_ = t - t0_;
    return false;
  }
  // The imaginary robot advances along the route by as much as the real one moved (lines 16–18).
  along_ += moved;
  const planning::Point2 ghost = route_.at(along_);
  sumDistance_ += std::hypot(x - ghost.x, y - ghost.y);
  ++steps_;
  if (moved < options_.stationarySpeed * dt) ++stationary_;  // line 19

  bool replanned = false;
  if (options_.replanInterval > 0.0 && t - lastReplan_ >= options_.replanInterval - kTimeEps) {
    lastReplan_ = t;
    replanned = replanFrom(x, y);
  }
  if (options_.distance == FinalDistance::Closest && t - lastSample_ >= kClosestSampleInterval - kTimeEps) {
    lastSample_ = t;
    // A route just planned from here is the one finalDistanceFrom(x, y) would plan.
    closest_ = std::min(closest_, replanned ? route_.length() : finalDistanceFrom(x, y));
  }
  return true;
}

planning::PlanResult AStarFitness::planFrom(double x, double y) const {
  planning::Cell here = grid_->cellAt(x, y);
  here.col = std::clamp(here.col, 0, grid_->cols() - 1);
  here.row = std::clamp(here.row, 0, grid_->rows() - 1);
  // Brushing an obstacle puts the core into the inflated zone: plan from the nearest free cell instead.
  const auto from = grid_->nearestOpen(here, std::max(grid_->cols(), grid_->rows()));
  if (!from) return {};
  return planner_->plan(*from, plan_.cells.back());
}

bool AStarFitness::replanFrom(double x, double y) {
  if (!planner_ || !plan_.found) return false;  // a precheck already decided the score
  const planning::PlanResult p = planFrom(x, y);
  if (!p.found) return false;  // keep following the old route
  route_ = planning::Polyline(planning::routeOf(p, {x, y}, {context_.goal.x, context_.goal.y}));
  along_ = 0.0;
  ++replans_;
  return true;
}

double AStarFitness::finalDistanceFrom(double x, double y) const {
  const planning::Point2 goal{context_.goal.x, context_.goal.y};
  const double straight = std::hypot(x - goal.x, y - goal.y);
  if (options_.distance == FinalDistance::Straight || !planner_ || !plan_.found) return straight;
  const planning::PlanResult p = planFrom(x, y);
  if (!p.found) return straight;
  return planning::Polyline(planning::routeOf(p, {x, y}, goal)).length();
}

double AStarFitness::finalDistance() const {
  const double last = finalDistanceFrom(lastX_, lastY_);
  return options_.distance == FinalDistance::Closest ? std::min(closest_, last) : last;
}

double AStarFitness::meanTrackingCm() const {
  return steps_ > 0 ? kCentimetresPerMetre * sumDistance_ / steps_ : 0.0;
}

double AStarFitness::stationaryPercent() const {
  return steps_ > 0 ? kTermBase * static_cast<double>(stationary_) / steps_ : 0.0;
}

Score AStarFitness::score() const {
  if (auto pre = precheck()) return *pre;
  // (100 − x)/10 maps x in [0, 100] onto [10, 0].
  constexpr double kPerPoint = kTermBase / kTermMax;
  const double fa = clampTerm((kTermBase - options_.trackingWeight * meanTrackingCm()) / kPerPoint);
  const double fg = reached_ ? kGoalBonus : 0.0;
  const double T = context_.seconds;
  const double fgt = reached_ ? clampTerm((T - reachTime_) / (T / kTermMax)) : 0.0;
  const double a = context_.arena->sizeX;
  // Inside the goal radius counts as at the goal, as for the basic goal fitness.
  const double df = reached_ ? 0.0 : finalDistance();
  const double fd = clampTerm(kTermMax / 2.0 * (2.0 * a - df) / a);  // Eq. 4.5: 5(2a − d_f)/a
  const double ft = clampTerm((kTermBase - stationaryPercent()) / kPerPoint);
  Score s;
  s.terms = {
      {kTermTracking, fa}, {kTermGoal, fg}, {kTermGoalTime, fgt}, {kTermDistance, fd}, {kTermStationary, ft}};
  s.fitness = fa + fg + fgt + fd + ft;
  s.reachedGoal = reached_;
  s.reachTime = reachTime_;
  return s;
}

}  // namespace recolab::fitness
