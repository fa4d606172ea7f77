// SPDX-License-Identifier: GPL-3.0-or-later
// Occupancy grids: arena rasterisation (including rotated boxes, checked against an independent formula),
// footprint inflation with hand-counted cells, and a gap narrower than the robot closing.

#include "recolab/planning/grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "recolab/planning/astar.hpp"
#include "support/fixtures.hpp"

namespace recolab::planning {
namespace {

constexpr double kGridCell = 0.05;

arena::Arena emptyArena(double sx, double sy) {
  arena::Arena a;
  a.sizeX = sx;
  a.sizeY = sy;
  return a;
}

TEST(Grid, ArenaCoversItsRectangle) {
  const OccupancyGrid g = OccupancyGrid::fromArena(emptyArena(4.0, 3.0), kGridCell);
  EXPECT_EQ(g.cols(), 80);
  EXPECT_EQ(g.rows(), 60);
  EXPECT_EQ(g.closedCount(), 0);
  EXPECT_EQ(g.cellAt(0.0, 0.0), (Cell{40, 30}));
  EXPECT_EQ(g.cellAt(-2.0, -1.5), (Cell{0, 0}));
  EXPECT_EQ(g.centre({0, 0}), (Point2{-2.0 + 0.025, -1.5 + 0.025}));
}

TEST(Grid, CellsStickingIntoTheWallAreClosed) {
  // 1.02 m is 20.4 cells: a 21st column is needed, and it reaches into the wall.
  const OccupancyGrid g = OccupancyGrid::fromArena(emptyArena(1.02, 1.0), kGridCell);
  EXPECT_EQ(g.cols(), 21);
  EXPECT_EQ(g.rows(), 20);
  EXPECT_EQ(g.closedCount(), 20);
  for (int r = 0; r < g.rows(); ++r) {
    EXPECT_TRUE(g.closed({20, r}));
    EXPECT_FALSE(g.closed({19, r}));
  }
}

TEST(Grid, AxisAlignedBoxClosesOverlappedCellsButNotTouchedOnes) {
  arena::Arena a = emptyArena(1.0, 1.0);
  // x in [0, 0.1], y in [0, 0.05]: exactly two cells; the neighbours only touch its edges.
  a.obstacles.push_back({0.05, 0.025, 0.1, 0.05, 0.2, 0.0});
  const OccupancyGrid g = OccupancyGrid::fromArena(a, kGridCell);
  EXPECT_EQ(g.closedCount(), 2);
  EXPECT_TRUE(g.closed(g.cellAt(0.01, 0.01)));
  EXPECT_TRUE(g.closed(g.cellAt(0.09, 0.04)));
  EXPECT_FALSE(g.closed(g.cellAt(-0.01, 0.01)));
  EXPECT_FALSE(g.closed(g.cellAt(0.11, 0.01)));
  EXPECT_FALSE(g.closed(g.cellAt(0.01, 0.06)));
}

TEST(Grid, RotatedBoxAt45DegreesIsADiamond) {
  // A 0.2 m square turned 45° about the origin is the diamond |x| + |y| < 0.1·sqrt2. A cell overlaps it
  // exactly when the cell's point nearest the origin is inside (L1 distance). Those L1 distances are
  // multiples of 0.05, never equal to 0.1414, so there is no borderline case.
  arena::Arena a = emptyArena(1.0, 1.0);
  a.obstacles.push_back({0.0, 0.0, 0.2, 0.2, 0.2, std::numbers::pi / 4});
  const OccupancyGrid g = OccupancyGrid::fromArena(a, kGridCell);
  const double half = 0.1 * std::numbers::sqrt2;
  int expected = 0;
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      const double x0 = -0.5 + c * kGridCell, y0 = -0.5 + r * kGridCell;
      const double nx = std::clamp(0.0, x0, x0 + kGridCell), ny = std::clamp(0.0, y0, y0 + kGridCell);
      const bool inside = std::abs(nx) + std::abs(ny) < half;
      expected += inside;
      EXPECT_EQ(g.closed({c, r}), inside) << "cell " << c << "," << r;
    }
  }
  // By hand: the 4 cells at the centre, plus along each axis 2 more, plus the 4 diagonal neighbours:
  // rings of L1 nearest distance 0 (4 cells), 0.05 (8 cells), 0.1 (12 cells) -> 24.
  EXPECT_EQ(expected, 24);
  EXPECT_EQ(g.closedCount(), 24);
  // Spot checks worked out by hand.
  EXPECT_TRUE(g.closed(g.cellAt(0.12, 0.02)));   // nearest point (0.10, 0): L1 0.10
  EXPECT_FALSE(g.closed(g.cellAt(0.12, 0.07)));  // (0.10, 0.05): 0.15
  EXPECT_TRUE(g.closed(g.cellAt(0.07, 0.07)));   // (0.05, 0.05): 0.10
  EXPECT_FALSE(g.closed(g.cellAt(0.17, 0.02)));  // (0.15, 0): 0.15
  // The unrotated square of the same size closes only a 4 x 4 block.
  a.obstacles[0].yaw = 0.0;
  EXPECT_EQ(OccupancyGrid::fromArena(a, kGridCell).closedCount(), 16);
}

TEST(Grid, InflationAroundOneCellByHand) {
  OccupancyGrid g(11, 11, kGridCell);
  g.setClosed({5, 5});
  // r = 0.06: neighbour gaps are 0.025 per axis (0.035 diagonally) < r; two cells away 0.075 > r.
  const OccupancyGrid a = g.inflated(0.06, false);
  EXPECT_EQ(a.closedCount(), 9);
  EXPECT_TRUE(a.closed({6, 6}));
  EXPECT_FALSE(a.closed({7, 5}));
  // r = 0.08: (2,0) gap 0.075 < r, (2,1) sqrt(0.075² + 0.025²) = 0.079 < r, (2,2) 0.106 > r: 25 - 4 corners.
  const OccupancyGrid b = g.inflated(0.08, false);
  EXPECT_EQ(b.closedCount(), 21);
  EXPECT_TRUE(b.closed({7, 6}));
  EXPECT_FALSE(b.closed({7, 7}));
  // The original is untouched and radius 0 changes nothing.
  EXPECT_EQ(g.closedCount(), 1);
  EXPECT_EQ(g.inflated(0.0), g);
}

TEST(Grid, InflationTreatsTheArenaEdgeAsAWall) {
  // 10 x 10 open cells, r = 0.06: only the outer ring's centres (0.025 from the edge) are within r.
  const OccupancyGrid g = OccupancyGrid::fromArena(emptyArena(0.5, 0.5), kGridCell, 0.06);
  EXPECT_EQ(g.closedCount(), 100 - 64);
  EXPECT_TRUE(g.closed({0, 4}));
  EXPECT_FALSE(g.closed({1, 4}));
}

// Two walls across y = 0 leaving a gap of `gap` m around x = 0.
arena::Arena gapArena(double gap) {
  arena::Arena a = emptyArena(2.0, 2.0);
  const double wallLength = (2.0 - gap) / 2.0;
  a.obstacles.push_back({-1.0 + wallLength / 2.0, 0.0, wallLength, 0.1, 0.2, 0.0});
  a.obstacles.push_back({1.0 - wallLength / 2.0, 0.0, wallLength, 0.1, 0.2, 0.0});
  return a;
}

TEST(Grid, GapNarrowerThanTheRobotCloses) {
  const double radius = 0.1;
  // 0.15 m < 2r: no cell centre in the gap is r away from both walls.
  const arena::Arena narrow = gapArena(0.15);
  EXPECT_TRUE(planOnArena(narrow, {0, -0.5}, {0, 0.5}).found);  // a point robot fits
  const PlanResult blocked = planOnArena(narrow, {0, -0.5}, {0, 0.5}, {kGridCell, radius});
  EXPECT_FALSE(blocked.found);
  EXPECT_NE(blocked.reason.find("cannot be reached"), std::string::npos) << blocked.reason;
  // 0.3 m = 2r + 2 cells: the middle cells keep their clearance, and the path goes straight through.
  const PlanResult through = planOnArena(gapArena(0.3), {0, -0.5}, {0, 0.5}, {kGridCell, radius});
  ASSERT_TRUE(through.found) << through.reason;
  EXPECT_NEAR(through.length, 1.0, kGridCell + test::kTight);
}

TEST(Grid, NearestOpenCell) {
  OccupancyGrid g(7, 7, kGridCell);
  for (int r = 2; r <= 4; ++r)
    for (int c = 2; c <= 4; ++c) g.setClosed({c, r});
  EXPECT_EQ(g.nearestOpen({0, 0}, 3), (Cell{0, 0}));
  // From the centre of the closed block the nearest open cells are 2 straight steps away; lowest row wins.
  EXPECT_EQ(g.nearestOpen({3, 3}, 3), (Cell{3, 1}));
  EXPECT_FALSE(g.nearestOpen({3, 3}, 1).has_value());
}

TEST(Grid, BadSizesAreErrors) {
  EXPECT_THROW(OccupancyGrid(0, 3, kGridCell), Error);
  EXPECT_THROW(OccupancyGrid(3, 3, 0.0), Error);
  EXPECT_THROW(OccupancyGrid::fromArena(emptyArena(4, 4), -0.05), Error);
  EXPECT_THROW(OccupancyGrid::fromArena(emptyArena(4, 4), kGridCell, -1.0), Error);
  EXPECT_THROW(OccupancyGrid::fromArena(emptyArena(4, 4), 1e-5), Error);
}

TEST(Grid, AsciiShowsClosedOpenAndMarks) {
  OccupancyGrid g(3, 2, kGridCell);
  g.setClosed({0, 1});
  EXPECT_EQ(g.toAscii({{2, 0}}), "#..\n..*\n");
}

}  // namespace
}  // namespace recolab::planning
