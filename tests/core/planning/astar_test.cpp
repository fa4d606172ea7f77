// SPDX-License-Identifier: GPL-3.0-or-later
// A* on hand-made grids (lengths worked out by hand), against an independent Bellman-Ford shortest path on
// random grids, and on the shipped arenas.

#include "recolab/planning/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>

#include "recolab/common/rng.hpp"
#include "support/fixtures.hpp"

namespace recolab::planning {
namespace {

constexpr double kCell = 0.05;
const double kSqrt2 = std::numbers::sqrt2;

// Checks that a found path is a chain of legal moves and that its length is the sum of their costs.
void expectLegalPath(const OccupancyGrid& g, const PlanResult& p, Cell start, Cell goal) {
  ASSERT_TRUE(p.found) << p.reason;
  ASSERT_FALSE(p.cells.empty());
  EXPECT_EQ(p.cells.front(), start);
  EXPECT_EQ(p.cells.back(), goal);
  ASSERT_EQ(p.points.size(), p.cells.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    EXPECT_FALSE(g.closed(p.cells[i]));
    EXPECT_EQ(p.points[i], g.centre(p.cells[i]));
    if (i == 0) continue;
    const int dc = p.cells[i].col - p.cells[i - 1].col, dr = p.cells[i].row - p.cells[i - 1].row;
    ASSERT_LE(std::abs(dc), 1);
    ASSERT_LE(std::abs(dr), 1);
    ASSERT_FALSE(dc == 0 && dr == 0);
    if (dc != 0 && dr != 0) {
      EXPECT_FALSE(g.closed({p.cells[i - 1].col + dc, p.cells[i - 1].row})) << "corner cut at step " << i;
      EXPECT_FALSE(g.closed({p.cells[i - 1].col, p.cells[i - 1].row + dr})) << "corner cut at step " << i;
      sum += kSqrt2 * g.cellSize();
    } else {
      sum += g.cellSize();
    }
  }
  EXPECT_NEAR(p.length, sum, test::kTight);
}

TEST(AStar, StraightCorridor) {
  const OccupancyGrid g(10, 1, kCell);
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {9, 0});
  expectLegalPath(g, p, {0, 0}, {9, 0});
  EXPECT_EQ(p.cells.size(), 10u);
  EXPECT_NEAR(p.length, 9 * kCell, test::kTight);
}

TEST(AStar, PureDiagonal) {
  const OccupancyGrid g(5, 5, kCell);
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {4, 4});
  expectLegalPath(g, p, {0, 0}, {4, 4});
  EXPECT_EQ(p.cells.size(), 5u);
  EXPECT_NEAR(p.length, 4 * kSqrt2 * kCell, test::kTight);
}

TEST(AStar, OctileMixOfDiagonalAndStraight) {
  // (0,0) -> (7,3): 3 diagonal + 4 straight moves.
  const OccupancyGrid g(8, 4, kCell);
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {7, 3});
  expectLegalPath(g, p, {0, 0}, {7, 3});
  EXPECT_NEAR(p.length, (3 * kSqrt2 + 4) * kCell, test::kTight);
}

TEST(AStar, AroundAWall) {
  // 5x5, column 2 closed in rows 0..3: the only gap is (2,4). (2,4) can only be entered from (1,4) and left
  // to (3,4) (diagonals past it would cut the corner of (2,3)), so the length is
  // octile((0,0),(1,4)) + 2 + octile((3,4),(4,0)) = 2(3 + sqrt2) + 2 cells.
  OccupancyGrid g(5, 5, kCell);
  for (int r = 0; r <= 3; ++r) g.setClosed({2, r});
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {4, 0});
  expectLegalPath(g, p, {0, 0}, {4, 0});
  EXPECT_NEAR(p.length, (8 + 2 * kSqrt2) * kCell, test::kTight);
}

TEST(AStar, NoCornerCutting) {
  // Only (1,0) closed: the diagonal (0,0)->(1,1) would graze it, so the path goes round: 2 straight moves.
  OccupancyGrid g(2, 2, kCell);
  g.setClosed({1, 0});
  PathPlanner planner(g);
  PlanResult p = planner.plan({0, 0}, {1, 1});
  expectLegalPath(g, p, {0, 0}, {1, 1});
  EXPECT_NEAR(p.length, 2 * kCell, test::kTight);
  // Both side cells closed: the two open cells touch only at a corner, so there is no path.
  g.setClosed({0, 1});
  p = planner.plan({0, 0}, {1, 1});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("cannot be reached"), std::string::npos) << p.reason;
}

TEST(AStar, ClosedGoalOrStartIsNoPathWithReason) {
  OccupancyGrid g(4, 4, kCell);
  g.setClosed({3, 3});
  PathPlanner planner(g);
  PlanResult p = planner.plan({0, 0}, {3, 3});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("goal"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("closed"), std::string::npos) << p.reason;
  p = planner.plan({3, 3}, {0, 0});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("start"), std::string::npos) << p.reason;
  p = planner.plan({0, 0}, {4, 0});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("outside"), std::string::npos) << p.reason;
}

TEST(AStar, EnclosedGoalIsNoPath) {
  OccupancyGrid g(9, 9, kCell);
  for (int d = -1; d <= 1; ++d) {
    g.setClosed({6 + d, 5});
    g.setClosed({6 + d, 7});
    g.setClosed({5, 6 + d});
    g.setClosed({7, 6 + d});
  }
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {6, 6});
  EXPECT_FALSE(p.found);
  EXPECT_TRUE(p.cells.empty());
  EXPECT_NE(p.reason.find("cannot be reached"), std::string::npos) << p.reason;
  // Everything reachable was explored before giving up: 81 cells - 8 ring cells - 1 enclosed.
  EXPECT_EQ(p.expanded, 81 - 8 - 1);
}

TEST(AStar, SameGoalAsStart) {
  const OccupancyGrid g(3, 3, kCell);
  PathPlanner planner(g);
  const PlanResult p = planner.plan({1, 1}, {1, 1});
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.cells.size(), 1u);
  EXPECT_DOUBLE_EQ(p.length, 0.0);
}

// Independent truth: Bellman-Ford over the same move rules, relaxing every edge until nothing changes.
double bellmanFord(const OccupancyGrid& g, Cell s, Cell t) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(static_cast<std::size_t>(g.cols() * g.rows()), inf);
  d[g.index(s)] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int r = 0; r < g.rows(); ++r) {
      for (int c = 0; c < g.cols(); ++c) {
        if (g.closed({c, r}) || d[g.index({c, r})] == inf) continue;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            if (dc == 0 && dr == 0) continue;
            const Cell n{c + dc, r + dr};
            if (g.closed(n)) continue;
            if (dc != 0 && dr != 0 && (g.closed({c + dc, r}) || g.closed({c, r + dr}))) continue;
            const double w = (dc != 0 && dr != 0) ? std::sqrt(2.0) * g.cellSize() : g.cellSize();
            const double nd = d[g.index({c, r})] + w;
            if (nd < d[g.index(n)] - 1e-12) {
              d[g.index(n)] = nd;
              changed = true;
            }
          }
        }
      }
    }
  }
  return d[g.index(t)];
}

TEST(AStar, MatchesBellmanFordOnRandomGrids) {
  Rng rng(20261213);
  int found = 0, missing = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int cols = rng.intIn(2, 18), rows = rng.intIn(2, 18);
    OccupancyGrid g(cols, rows, rng.uniform(0.02, 0.2));
    const double density = rng.uniform(0.0, 0.45);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (rng.chance(density)) g.setClosed({c, r});
    const Cell s{rng.intIn(0, cols - 1), rng.intIn(0, rows - 1)};
    const Cell t{rng.intIn(0, cols - 1), rng.intIn(0, rows - 1)};
    g.setClosed(s, false);
    g.setClosed(t, false);
    PathPlanner planner(g);
    const PlanResult p = planner.plan(s, t);
    const double truth = bellmanFord(g, s, t);
    SCOPED_TRACE("trial " + std::to_string(trial) + "\n" + g.toAscii({s, t}));
    if (std::isinf(truth)) {
      EXPECT_FALSE(p.found);
      ++missing;
    } else {
      expectLegalPath(g, p, s, t);
      EXPECT_NEAR(p.length, truth, test::kTight);
      ++found;
    }
  }
  // The sample must exercise both outcomes to mean anything.
  EXPECT_GE(found, 50);
  EXPECT_GE(missing, 3);
}

TEST(AStar, PlannerIsReusableAndDeterministic) {
  OccupancyGrid g(12, 12, kCell);
  for (int r = 2; r < 10; ++r) g.setClosed({6, r});
  PathPlanner planner(g);
  const PlanResult a = planner.plan({1, 6}, {11, 6});
  const PlanResult other = planner.plan({0, 0}, {11, 11});
  const PlanResult b = planner.plan({1, 6}, {11, 6});
  ASSERT_TRUE(a.found && other.found && b.found);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.length, b.length);
}

TEST(PlanOnArena, OpenArenaToGoalAIsTheStraightDiagonal) {
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/open.json");
  const PlanResult p = planOnArena(a, {0, 0}, {-1.5, 1.5});
  ASSERT_TRUE(p.found) << p.reason;
  const double straight = std::hypot(1.5, 1.5);
  EXPECT_NEAR(p.length, straight, kCell);
  // Cells (40,40) -> (10,70): 30 diagonal moves exactly.
  EXPECT_EQ(p.cells.front(), (Cell{40, 40}));
  EXPECT_EQ(p.cells.back(), (Cell{10, 70}));
  EXPECT_NEAR(p.length, 30 * kSqrt2 * kCell, test::kTight);
}

TEST(PlanOnArena, ThesisGoalCNeedsADetourAroundTheWideWall) {
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/thesis-obstacles.json");
  const arena::Goal c = *a.findGoal("C");
  const PlanResult p = planOnArena(a, {0, 0}, {c.x, c.y}, {kCell, 0.1});
  ASSERT_TRUE(p.found) << p.reason;
  // The wall spans x in [-0.8, 0.8] at y = -0.8; going round its end is at least
  // |start - (0.8+r, -0.8)| + |(0.8+r, -0.8) - goal| with r the footprint.
  const double around = std::hypot(0.9, 0.8) + std::hypot(0.9, 0.6);
  EXPECT_GT(p.length, around - 2 * kCell);
  EXPECT_LT(p.length, around + 0.5);
  const arena::Goal b = *a.findGoal("B");
  EXPECT_TRUE(planOnArena(a, {0, 0}, {b.x, b.y}, {kCell, 0.1}).found);
}

// The largest distance of a route's points from the straight line through the start (the origin) and `goal`.
double largestDeviation(const PlanResult& p, Point2 goal) {
  const double n = std::hypot(goal.x, goal.y);
  double worst = 0;
  for (const Point2& q : p.points) worst = std::max(worst, std::abs(q.x * goal.y - q.y * goal.x) / n);
  return worst;
}

// Section 4.3 of the thesis: "B could be reached without a major change in trajectory". In
// thesis-obstacles the wall's end (0.8, -0.8) and the bar at x = 1 stand on the straight line to B, so the
// route goes round them; thesis-obstacles-straight-b moves them off it, and keeps C behind a wall.
TEST(PlanOnArena, TheStraightBLayoutKeepsTheRouteToBStraightAndCBehindTheWall) {
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/thesis-obstacles-straight-b.json");
  const arena::Arena old = arena::loadArena(test::sourceDir() / "arenas/thesis-obstacles.json");
  const arena::Goal b = *a.findGoal("B");
  const arena::Goal c = *a.findGoal("C");
  const double straightB = std::hypot(b.x, b.y);
  for (const double r : {0.0, 0.15, 0.25, 0.35}) {
    SCOPED_TRACE(r);
    const PlanResult toB = planOnArena(a, {0, 0}, {b.x, b.y}, {kCell, r});
    ASSERT_TRUE(toB.found) << toB.reason;
    // As the arena's description states: at most 5 % longer than the line, and within 0.15 m of it (the
    // cells' centres stray up to half a cell's diagonal from it even in the open).
    EXPECT_LE(toB.length, 1.05 * straightB);
    EXPECT_LE(largestDeviation(toB, {b.x, b.y}), 0.15);
    const PlanResult oldB = planOnArena(old, {0, 0}, {b.x, b.y}, {kCell, r});
    ASSERT_TRUE(oldB.found) << oldB.reason;
    EXPECT_GT(oldB.length, 1.15 * straightB);  // the detour thesis-obstacles asks for
    EXPECT_GT(largestDeviation(oldB, {b.x, b.y}), 0.4);
    // C: the wall spans x in [-0.9, 0.4] at y = -0.8; round its east end is at least
    // |start - (0.4 + r, -0.8)| + |(0.4 + r, -0.8) - C| (the west end is farther).
    const PlanResult toC = planOnArena(a, {0, 0}, {c.x, c.y}, {kCell, r});
    ASSERT_TRUE(toC.found) << toC.reason;
    const double around = std::hypot(0.4 + r, 0.8) + std::hypot(0.4 + r, 0.6);
    EXPECT_GT(toC.length, around - 2 * kCell);
    EXPECT_GT(toC.length, 1.2 * std::hypot(c.x, c.y));
  }
}

TEST(PlanOnArena, MazeIsSolvable) {
  const arena::Arena a = arena::loadArena(test::sourceDir() / "arenas/maze.json");
  const PlanResult p = planOnArena(a, {a.start().x, a.start().y}, {1.6, 1.6}, {kCell, 0.1});
  ASSERT_TRUE(p.found) << p.reason;
  // Three staggered walls force a zig-zag: much longer than the 4.5 m diagonal.
  EXPECT_GT(p.length, 8.0);
}

TEST(PlanOnArena, PointsOutsideTheArena) {
  const arena::Arena a;  // 4 x 4, empty
  PlanResult p = planOnArena(a, {0, 0}, {2.5, 0});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("outside the arena"), std::string::npos) << p.reason;
  // The far edge itself is inside (it belongs to the last cell), but the wall inflation closes it.
  p = planOnArena(a, {0, 0}, {2.0, 2.0}, {kCell, 0.05});
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("goal"), std::string::npos) << p.reason;
  EXPECT_TRUE(planOnArena(a, {0, 0}, {2.0, 2.0}).found);
}

TEST(Polyline, WalksByArcLength) {
  const Polyline line({{0, 0}, {3, 0}, {3, 4}});
  EXPECT_DOUBLE_EQ(line.length(), 7.0);
  EXPECT_EQ(line.at(-1.0), (Point2{0, 0}));
  EXPECT_EQ(line.at(1.5), (Point2{1.5, 0}));
  EXPECT_EQ(line.at(3.0), (Point2{3, 0}));
  EXPECT_EQ(line.at(5.0), (Point2{3, 2}));
  EXPECT_EQ(line.at(9.0), (Point2{3, 4}));
  const Polyline single({{1, 2}});
  EXPECT_DOUBLE_EQ(single.length(), 0.0);
  EXPECT_EQ(single.at(1.0), (Point2{1, 2}));
  EXPECT_THROW(Polyline(std::vector<Point2>{}), Error);
}

TEST(Route, ReplacesEndCellCentresByTheRealPoints) {
  const OccupancyGrid g(4, 1, 1.0);
  PathPlanner planner(g);
  const PlanResult p = planner.plan({0, 0}, {3, 0});
  const auto route = routeOf(p, {0.1, 0.2}, {3.9, 0.4});
  ASSERT_EQ(route.size(), 4u);
  EXPECT_EQ(route.front(), (Point2{0.1, 0.2}));
  EXPECT_EQ(route[1], (Point2{1.5, 0.5}));
  EXPECT_EQ(route[2], (Point2{2.5, 0.5}));
  EXPECT_EQ(route.back(), (Point2{3.9, 0.4}));
}

}  // namespace
}  // namespace recolab::planning
