// SPDX-License-Identifier: GPL-3.0-or-later
// The A* fitness (Algorithm 2, Eqs. 4.1–4.6) on scripted trajectories, every term against hand-computed
// values; the replanning variant; the prechecks.

#include "recolab/fitness/astar_fitness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/fixtures.hpp"

namespace recolab::fitness {
namespace {

constexpr double kDt = 0.04;    // 25 Hz control
constexpr double kT = 10.0;     // evaluation length, s
constexpr double kSpeed = 0.1;  // m/s: 4 mm per control step
constexpr double kStep = kSpeed * kDt;
// Start and goals at cell centres of the 5 cm grid of the 4 m open arena, so straight routes are exact lines.
constexpr double kC = 0.025;

arena::Arena openArena() {
  arena::Arena a;  // 4 x 4 m, no obstacles
  return a;
}

FitnessContext context(const arena::Arena& a, double gx, double gy, double sx = kC, double sy = kC) {
  FitnessContext c;
  c.arena = &a;
  c.goal = arena::Goal{"G", gx, gy, 0.1};
  c.start = arena::Pose2{sx, sy, 0.0};
  c.parts = 5;
  c.footprintRadius = 0.0;
  c.seconds = kT;
  c.controlPeriod = kDt;
  return c;
}

AStarOptions thesis() {
  return AStarOptions{};
}

// Steps 1..N at t = k·dt; returns the number of observe calls that continued.
template <typename Pos>
int drive(AStarFitness& f, int steps, Pos pos) {
  const auto p0 = pos(0);
  f.beginAt(0.0, p0.x, p0.y);
  int tracked = 0;
  for (int k = 1; k <= steps; ++k) {
    const auto p = pos(k);
    if (!f.observePose(k * kDt, p.x, p.y)) break;
    ++tracked;
  }
  return tracked;
}

TEST(AStarFitness, GoalReachedAtTime) {
  // Straight route along y = 0.025 from x = 0.025 to the goal 1.05 m away. At 4 mm per step the goal
  // radius 0.1 is entered when 0.004k >= 0.95, i.e. k = 238, t = 9.52 s:
  // f_g = 50, f_gt = (10 − 9.52)/(10/10) = 0.48, f_a = 10 (on the route), f_d = 10 (reached), f_t = 10.
  const arena::Arena a = openArena();
  AStarFitness f(context(a, kC + 1.05, kC), thesis());
  ASSERT_FALSE(f.precheck().has_value()) << f.precheckReason();
  EXPECT_NEAR(f.plan().length, 1.05, test::kTight);
  const int tracked = drive(f, 250, [](int k) { return planning::Point2{kC + kStep * k, kC}; });
  EXPECT_EQ(tracked, 237);
  const Score s = f.score();
  EXPECT_TRUE(s.reachedGoal);
  EXPECT_NEAR(s.reachTime, 9.52, test::kTight);
  EXPECT_DOUBLE_EQ(s.term("f_g"), 50.0);
  EXPECT_NEAR(s.term("f_gt"), 0.48, test::kTight);
  EXPECT_NEAR(s.term("f_a"), 10.0, test::kTight);
  EXPECT_DOUBLE_EQ(s.term("f_d"), 10.0);
  EXPECT_DOUBLE_EQ(s.term("f_t"), 10.0);
  EXPECT_NEAR(s.fitness, 80.48, test::kTight);
  ASSERT_EQ(s.terms.size(), 5u);
  EXPECT_EQ(s.terms[0].first, "f_a");
  EXPECT_EQ(s.terms[4].first, "f_t");
  // After the goal the evaluation is over.
  EXPECT_FALSE(f.observePose(9.56, kC, kC));
  EXPECT_EQ(f.score(), s);
}

TEST(AStarFitness, StationaryRobotCountsEveryStep) {
  // Never moves: s = every step (S = 100 %) so f_t = 0; the imaginary robot does not move either, so
  // Σd = 0 and f_a = 10 (a known weakness of Eq. 4.2, kept for fidelity); d_f = |(−1.5, 1.5)| = 2.1213,
  // f_d = 5(8 − 2.1213)/4 = 7.3483.
  const arena::Arena a = openArena();
  AStarFitness f(context(a, kC - 1.5, kC + 1.5), thesis());
  drive(f, 250, [](int) { return planning::Point2{kC, kC}; });
  EXPECT_DOUBLE_EQ(f.stationaryPercent(), 100.0);
  const Score s = f.score();
  const double df = std::hypot(1.5, 1.5);
  EXPECT_DOUBLE_EQ(s.term("f_t"), 0.0);
  EXPECT_DOUBLE_EQ(s.term("f_a"), 10.0);
  EXPECT_NEAR(s.term("f_d"), 5.0 * (8.0 - df) / 4.0, test::kTight);
  EXPECT_DOUBLE_EQ(s.term("f_g"), 0.0);
  EXPECT_DOUBLE_EQ(s.term("f_gt"), 0.0);
  EXPECT_FALSE(s.reachedGoal);
  EXPECT_NEAR(s.fitness, 10.0 + 5.0 * (8.0 - df) / 4.0, test::kTight);
}

TEST(AStarFitness, HalfTheTimeStationary) {
  // Drives along the route for 125 steps, then stops for 125: S = 50 %, f_t = 5. Creeping at 0.005 m/s
  // (below stationarySpeed 0.01) also counts as stationary.
  const arena::Arena a = openArena();
  AStarFitness f(context(a, kC + 1.5, kC), thesis());
  drive(f, 250, [](int k) {
    const double x = k <= 125 ? kC + kStep * k : kC + kStep * 125 + 0.005 * kDt * (k - 125);
    return planning::Point2{x, kC};
  });
  EXPECT_NEAR(f.stationaryPercent(), 50.0, test::kTight);
  EXPECT_NEAR(f.score().term("f_t"), 5.0, test::kTight);
}

TEST(AStarFitness, PerpendicularRobotTracksBadlyByHand) {
  // The route runs along +x; the robot drives along +y at the same speed. At step k the real robot is at
  // (0, 0.004k) and the imaginary one at (0.004k, 0) relative to the start: d_k = 0.004·k·sqrt2.
  // Mean over 250 steps: 0.004·sqrt2·125.5 m = 70.99 cm. f_a = (100 − w·70.99)/10.
  const double meanCm = 100.0 * kStep * std::numbers::sqrt2 * 125.5;
  const arena::Arena a = openArena();
  const auto ctx = context(a, kC + 1.05, kC);
  auto run = [&](double w) {
    AStarOptions o = thesis();
    o.trackingWeight = w;
    AStarFitness f(ctx, o);
    drive(f, 250, [](int k) { return planning::Point2{kC, kC + kStep * k}; });
    EXPECT_NEAR(f.meanTrackingCm(), meanCm, test::kTight);
    return f.score();
  };
  const Score s1 = run(1.0);
  EXPECT_NEAR(s1.term("f_a"), (100.0 - meanCm) / 10.0, test::kTight);
  EXPECT_NEAR(run(0.5).term("f_a"), (100.0 - 0.5 * meanCm) / 10.0, test::kTight);
  EXPECT_DOUBLE_EQ(run(2.0).term("f_a"), 0.0);  // 100 − 142 < 0: clamped
  // Final position (0.025, 1.025) vs goal (1.075, 0.025): d_f = hypot(1.05, 1.0); f_t = 10 (always moving).
  EXPECT_NEAR(s1.term("f_d"), 5.0 * (8.0 - std::hypot(1.05, 1.0)) / 4.0, test::kTight);
  EXPECT_DOUBLE_EQ(s1.term("f_t"), 10.0);
}

TEST(AStarFitness, FollowingTheRouteAroundTheWallScoresFullTracking) {
  // Goal C of the thesis arena lies behind the wide wall: the route bends around it. A robot that drives
  // exactly along the route at constant speed keeps the imaginary robot beside it (Σd ≈ 0, only the chords
  // cut across the route's corners), so f_a ≈ 10, and it reaches the goal.
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/thesis-obstacles.json");
  FitnessContext ctx = context(a, 0.0, -1.4, 0.0, 0.0);
  ctx.footprintRadius = 0.1;
  ctx.seconds = 100.0;
  AStarFitness f(ctx, thesis());
  ASSERT_FALSE(f.precheck().has_value()) << f.precheckReason();
  const planning::Polyline route = f.route();
  EXPECT_GT(route.length(), 2.5);  // the detour: the straight line is 1.4 m
  const int steps = static_cast<int>(100.0 / kDt);
  drive(f, steps, [&](int k) { return route.at(kStep * k); });
  const Score s = f.score();
  EXPECT_TRUE(s.reachedGoal);
  EXPECT_NEAR(s.term("f_a"), 10.0, 0.02);
  EXPECT_LT(f.meanTrackingCm(), 0.2);
  EXPECT_DOUBLE_EQ(s.term("f_g"), 50.0);
  // Reached at the first scripted position within 0.1 m of the goal.
  int first = 1;
  while (std::hypot(route.at(kStep * first).x - 0.0, route.at(kStep * first).y + 1.4) > 0.1) ++first;
  EXPECT_NEAR(s.reachTime, first * kDt, test::kTight);
  EXPECT_LT(s.reachTime, route.length() / kSpeed);
  EXPECT_NEAR(s.term("f_gt"), (100.0 - s.reachTime) / 10.0, test::kTight);
  EXPECT_NEAR(s.fitness, 50.0 + 10.0 + 10.0 + s.term("f_gt") + s.term("f_a"), test::kTight);
}

// f_d of a robot that stops at `stop` after driving there in a straight line from the start (0, 0) of the
// thesis arena, towards goal C behind the wide wall (x in [−0.8, 0.8], y in [−0.85, −0.75]).
double distanceTermAfterStoppingAt(planning::Point2 stop, bool route, double* routeMetres = nullptr) {
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/thesis-obstacles.json");
  FitnessContext ctx = context(a, 0.0, -1.4, 0.0, 0.0);
  ctx.footprintRadius = 0.1;
  ctx.seconds = 100.0;
  AStarOptions o = thesis();
  o.maxParts = 0;
  o.replanInterval = 1.0;
  o.distance = route ? FinalDistance::Route : FinalDistance::Straight;
  AStarFitness f(ctx, o);
  EXPECT_FALSE(f.precheck().has_value()) << f.precheckReason();
  const int steps = 250;
  drive(f, steps, [&](int k) {
    const double u = static_cast<double>(k) / steps;
    return planning::Point2{u * stop.x, u * stop.y};
  });
  if (routeMetres) *routeMetres = f.finalDistanceFrom(stop.x, stop.y);
  return f.score().term("f_d");
}

TEST(AStarFitness, RouteDistanceScoresTheWayAroundTheWall) {
  // Stopped in front of the wall's middle, at (0, −0.6): 0.8 m from C in a straight line, so Eq. 4.5 gives
  // f_d = 5(8 − 0.8)/4 = 9.0 — more than a robot that has gone past the wall's left end, at (−0.95, −0.8),
  // 1.1236 m from C: 5(8 − 1.1236)/4 = 8.595. The straight line rewards walking into the wall. (The gap at
  // the wall's right end, 15 cm to the narrow wall beside it, is closed for a 10 cm footprint.)
  double routeMiddle = 0.0, routeEnd = 0.0;
  EXPECT_NEAR(distanceTermAfterStoppingAt({0.0, -0.6}, false), 9.0, test::kTight);
  EXPECT_NEAR(distanceTermAfterStoppingAt({-0.95, -0.8}, false), 5.0 * (8.0 - std::hypot(0.95, 0.6)) / 4.0,
              1e-9);
  const double middle = distanceTermAfterStoppingAt({0.0, -0.6}, true, &routeMiddle);
  const double end = distanceTermAfterStoppingAt({-0.95, -0.8}, true, &routeEnd);
  // Along the route, the way from the wall's middle goes round its (left) end. With the wall inflated by at
  // least 5 cm the shortest path in the plane runs (0, −0.6) → (0.85, −0.7) → (0.85, −0.9) → (0, −1.4):
  // 0.8559 + 0.2 + 0.9862 = 2.042 m; an 8-connected grid path is at most 8.24 % longer than the straight
  // path it replaces (octile against Euclidean); the 10 cm inflation adds at most 0.2 m, the grid a cell or
  // two at the ends.
  const double lower = std::hypot(0.85, 0.1) + 0.2 + std::hypot(0.85, 0.5);
  EXPECT_GT(routeMiddle, lower);
  EXPECT_LT(routeMiddle, (lower + 0.2) * 1.0824 + 0.1);
  EXPECT_NEAR(middle, 5.0 * (8.0 - routeMiddle) / 4.0, test::kTight);
  // Past the wall's end the route only bends round the inflated corner (−0.9, −0.95): 0.158 + 1.006 m.
  const double aroundCorner = std::hypot(0.05, 0.15) + std::hypot(0.9, 0.45);
  EXPECT_GE(routeEnd, std::hypot(0.95, 0.6) - 1e-9);
  EXPECT_LT(routeEnd, aroundCorner * 1.0824 + 0.1);
  // So the ranking flips: past the end now scores more than in front of the middle.
  EXPECT_GT(end, middle + 1.0);
}

TEST(AStarFitness, RouteDistanceInTheOpenIsTheStraightLine) {
  // No obstacle between the end point and the goal, on the same grid row: the route is the straight line.
  const arena::Arena a = openArena();
  AStarOptions o = thesis();
  o.distance = FinalDistance::Route;
  AStarFitness f(context(a, kC + 1.05, kC), o);
  drive(f, 50, [](int k) { return planning::Point2{kC + 0.002 * k, kC}; });  // ends 0.1 m along
  EXPECT_NEAR(f.finalDistanceFrom(kC + 0.1, kC), 0.95, test::kTight);
  EXPECT_NEAR(f.score().term("f_d"), 5.0 * (8.0 - 0.95) / 4.0, test::kTight);
}

// Towards a goal 1.05 m ahead in the open at 4 mm a step for 8 s (to 0.25 m from it, never within its
// 0.1 m radius), then back for 2 s (ending 0.45 m from it); f_d under the given distance rule.
double distanceTermAfterTurningBack(FinalDistance rule, double replanInterval) {
  const arena::Arena a = openArena();
  AStarOptions o = thesis();
  o.distance = rule;
  o.replanInterval = replanInterval;
  AStarFitness f(context(a, kC + 1.05, kC), o);
  const int out = 200, back = 50;
  EXPECT_EQ(drive(f, out + back,
                  [](int k) {
                    return planning::Point2{kC + kStep * (k <= out ? k : 2 * out - k), kC};
                  }),
            out + back);
  EXPECT_FALSE(f.score().reachedGoal);
  return f.score().term("f_d");
}

TEST(AStarFitness, ClosestDistanceScoresTheNearestApproach) {
  // In the open the route is the straight line. Ending 0.45 m from the goal: f_d = 5(8 − 0.45)/4 = 9.4375
  // for the straight line and for the route; the nearest sample, at t = 8 s, is 0.25 m from it:
  // 5(8 − 0.25)/4 = 9.6875.
  EXPECT_NEAR(distanceTermAfterTurningBack(FinalDistance::Straight, 0.0), 9.4375, test::kTight);
  EXPECT_NEAR(distanceTermAfterTurningBack(FinalDistance::Route, 0.0), 9.4375, test::kTight);
  EXPECT_NEAR(distanceTermAfterTurningBack(FinalDistance::Closest, 0.0), 9.6875, test::kTight);
  // Replanning every second samples the replanned routes instead of planning again: the same distances.
  EXPECT_DOUBLE_EQ(distanceTermAfterTurningBack(FinalDistance::Closest, 1.0),
                   distanceTermAfterTurningBack(FinalDistance::Closest, 0.0));
}

TEST(AStarFitness, ClosestDistanceCountsTheFinalPosition) {
  // 26 steps towards the goal: the one sample, at t = 1 s (step 25), is 0.95 m from it; the final
  // position, after the last sample, 0.946 m.
  const arena::Arena a = openArena();
  AStarOptions o = thesis();
  o.distance = FinalDistance::Closest;
  AStarFitness f(context(a, kC + 1.05, kC), o);
  drive(f, 26, [](int k) { return planning::Point2{kC + kStep * k, kC}; });
  EXPECT_NEAR(f.finalDistance(), 1.05 - 26 * kStep, test::kTight);
  EXPECT_NEAR(f.score().term("f_d"), 5.0 * (8.0 - (1.05 - 26 * kStep)) / 4.0, test::kTight);
}

TEST(AStarFitness, DistanceTermClampsAtZeroInALongNarrowArena) {
  // a = 1 m wide, the goal 8.95 m away: 5(2 − 8.95)/1 < 0 → f_d = 0.
  arena::Arena a;
  a.sizeX = 1.0;
  a.sizeY = 10.0;
  AStarFitness f(context(a, kC, 4.475, kC, -4.475), thesis());
  ASSERT_FALSE(f.precheck().has_value()) << f.precheckReason();
  drive(f, 10, [](int) { return planning::Point2{kC, -4.475}; });
  EXPECT_DOUBLE_EQ(f.score().term("f_d"), 0.0);
}

TEST(AStarFitness, TooManyPartsScoresZeroBeforeSimulating) {
  const arena::Arena a = openArena();
  FitnessContext ctx = context(a, 1.0, 1.0);
  ctx.parts = 16;
  AStarFitness f(ctx, thesis());
  const auto pre = f.precheck();
  ASSERT_TRUE(pre.has_value());
  EXPECT_DOUBLE_EQ(pre->fitness, 0.0);
  ASSERT_EQ(pre->terms.size(), 5u);
  for (const auto& [name, value] : pre->terms) EXPECT_DOUBLE_EQ(value, 0.0) << name;
  EXPECT_NE(f.precheckReason().find("16 parts"), std::string::npos) << f.precheckReason();
  // Simulated anyway: it asks to stop at once and still scores 0.
  f.beginAt(0.0, 0.0, 0.0);
  EXPECT_FALSE(f.observePose(kDt, 0.5, 0.5));
  EXPECT_EQ(f.score(), *pre);
  ctx.parts = 15;
  EXPECT_FALSE(AStarFitness(ctx, thesis()).precheck().has_value());
  // The improved variant keeps large robots (maxParts <= 0: no limit).
  ctx.parts = 40;
  AStarOptions replan = thesis();
  replan.maxParts = 0;
  replan.replanInterval = 1.0;
  EXPECT_FALSE(AStarFitness(ctx, replan).precheck().has_value());
}

TEST(AStarFitness, NoPathScoresZeroWithTheReason) {
  arena::Arena a = openArena();
  // A closed box of four walls around the goal (1, 1).
  a.obstacles = {{1.0, 1.3, 0.7, 0.1, 0.2, 0.0},
                 {1.0, 0.7, 0.7, 0.1, 0.2, 0.0},
                 {0.7, 1.0, 0.1, 0.7, 0.2, 0.0},
                 {1.3, 1.0, 0.1, 0.7, 0.2, 0.0}};
  AStarFitness f(context(a, 1.0, 1.0), thesis());
  ASSERT_TRUE(f.precheck().has_value());
  EXPECT_DOUBLE_EQ(f.score().fitness, 0.0);
  EXPECT_NE(f.precheckReason().find("no A* path"), std::string::npos) << f.precheckReason();
  // Inflation by a large footprint closes the goal cell itself: also no path, and the reason says so.
  arena::Arena open = openArena();
  open.obstacles = {{1.0, 1.15, 0.4, 0.1, 0.2, 0.0}};
  FitnessContext big = context(open, 1.0, 1.0);
  big.footprintRadius = 0.2;
  AStarFitness g(big, thesis());
  ASSERT_TRUE(g.precheck().has_value());
  EXPECT_NE(g.precheckReason().find("goal"), std::string::npos) << g.precheckReason();
  EXPECT_NE(g.precheckReason().find("closed"), std::string::npos) << g.precheckReason();
}

TEST(AStarFitness, ReplanningRestartsTheImaginaryRobotOnANewRoute) {
  // For 1 s the robot drives along +y (perpendicular to the route along +x): d_k = 0.004·k·sqrt2 for
  // k = 1..25, Σd = 0.004·sqrt2·325 m. At t = 1 s the replanning variant plans from the robot's cell and
  // restarts the imaginary robot there; the script then follows whichever route is current, so later steps
  // add (almost) nothing. The thesis variant keeps comparing with the old route and tracks far worse.
  const arena::Arena a = openArena();
  const auto ctx = context(a, kC + 1.05, kC);
  AStarOptions o = thesis();
  o.replanInterval = 1.0;
  AStarFitness f(ctx, o);
  f.beginAt(0.0, kC, kC);
  double x = kC, y = kC, s = 0.0;
  int tracked = 0, seenReplans = 0;
  for (int k = 1; k <= 400; ++k) {
    if (k <= 25) {
      y = kC + kStep * k;
    } else {
      if (f.replans() != seenReplans) {  // a new route starts at the robot
        seenReplans = f.replans();
        s = 0.0;
      }
      s += kStep;
      const planning::Point2 p = f.route().at(s);
      x = p.x;
      y = p.y;
    }
    if (!f.observePose(k * kDt, x, y)) break;
    ++tracked;
    if (k == 25) {
      ASSERT_EQ(f.replans(), 1);
      EXPECT_EQ(f.route().points().front(), (planning::Point2{kC, kC + 25 * kStep}));
    }
  }
  const Score sc = f.score();
  EXPECT_TRUE(sc.reachedGoal);
  EXPECT_GE(f.replans(), 2);
  const double sumDetour = kStep * std::numbers::sqrt2 * 325.0;
  EXPECT_NEAR(f.meanTrackingCm() * tracked / 100.0, sumDetour, 0.02);

  // The same first second without replanning, then straight back to the route and along it.
  AStarFitness g(ctx, thesis());
  g.beginAt(0.0, kC, kC);
  for (int k = 1; k <= 400; ++k) {
    const double yy = k <= 25 ? kC + kStep * k : std::max(kC, kC + kStep * (50 - k));
    const double xx = k <= 50 ? kC : kC + kStep * (k - 50);
    if (!g.observePose(k * kDt, xx, yy)) break;
  }
  EXPECT_GT(g.meanTrackingCm(), 2.0 * f.meanTrackingCm());
}

TEST(AStarFitness, BeginResetsForTheNextTrial) {
  const arena::Arena a = openArena();
  AStarFitness f(context(a, kC + 1.05, kC), thesis());
  drive(f, 250, [](int) { return planning::Point2{kC, kC}; });
  const Score stationary = f.score();
  drive(f, 250, [](int k) { return planning::Point2{kC + kStep * k, kC}; });
  EXPECT_TRUE(f.score().reachedGoal);
  drive(f, 250, [](int) { return planning::Point2{kC, kC}; });
  EXPECT_EQ(f.score(), stationary);
}

TEST(AStarFitness, ContextErrors) {
  const arena::Arena a = openArena();
  FitnessContext c = context(a, 1.0, 1.0);
  c.arena = nullptr;
  EXPECT_THROW(AStarFitness(c, thesis()), Error);
  c = context(a, 1.0, 1.0);
  c.seconds = 0.0;
  EXPECT_THROW(AStarFitness(c, thesis()), Error);
}

}  // namespace
}  // namespace recolab::fitness
