// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file A* shortest paths on an occupancy grid (SPEC §5.3, thesis Algorithm 2 line 9).
///
/// 8-connected: a straight move costs one cell size, a diagonal move √2 cell sizes; a diagonal move is
/// allowed only when both cells it cuts past are open (no corner cutting through closed cells). The
/// heuristic is the Euclidean distance between cell centres, which never overestimates the remaining cost,
/// so the first path found is a shortest one. Ties are broken by insertion order: same grid, same path.

#include <string>
#include <vector>

#include "recolab/planning/grid.hpp"

namespace recolab::planning {

/// The answer of a search. When !found, `reason` says why (start closed, goal enclosed, ...).
struct PlanResult {
  bool found = false;
  std::string reason;
  std::vector<Cell> cells;     ///< start cell first, goal cell last
  std::vector<Point2> points;  ///< centres of `cells`, m
  double length = 0.0;         ///< sum of move costs, m
  int expanded = 0;            ///< cells taken off the open list (for benchmarks and tests)
};

/// An A* search over one grid, keeping its work buffers between calls so that replanning during an
/// evaluation allocates nothing after the first search. Holds a reference: the grid must outlive it.
class PathPlanner {
 public:
  explicit PathPlanner(const OccupancyGrid& grid);

  const OccupancyGrid& grid() const { return *grid_; }

  /// Shortest path from `start` to `goal`. Never throws for unreachable or closed cells: returns
  /// found = false with the reason.
  PlanResult plan(Cell start, Cell goal);

 private:
  struct Node {
    double f;
    int order;
    int cell;
  };
  const OccupancyGrid* grid_;
  std::vector<double> cost_;
  std::vector<int> parent_;
  std::vector<unsigned char> done_;
  std::vector<Node> heap_;
};

/// What planOnArena needs besides the arena.
struct PlanOptions {
  double cellSize = kDefaultCellSize;  ///< m
  double footprintRadius = 0.0;        ///< m: obstacle inflation
};

/// Builds the arena's grid (OccupancyGrid::fromArena) and plans from the cell of `start` to the cell of
/// `goal`. Points outside the arena give found = false with the reason.
PlanResult planOnArena(const arena::Arena& arena, Point2 start, Point2 goal, const PlanOptions& options = {});

/// The metric route a robot would drive: the exact `start`, the centres of the inner path cells, the exact
/// `goal` (the first and last cell centres are replaced by the real points).
std::vector<Point2> routeOf(const PlanResult& path, Point2 start, Point2 goal);

/// A polyline walked by arc length (the thesis's "imaginary robot following the A* route").
class Polyline {
 public:
  Polyline() = default;
  /// Needs at least one point.
  explicit Polyline(std::vector<Point2> points);

  const std::vector<Point2>& points() const { return points_; }
  /// Total length, m.
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  /// The point at arc length s (clamped to [0, length()]).
  Point2 at(double s) const;

 private:
  std::vector<Point2> points_;
  std::vector<double> cumulative_;  ///< arc length at each point
};

}  // namespace recolab::planning
