// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/planning/astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace recolab::planning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The 8 moves: straight ones first, then diagonals (the order fixes tie-breaking, hence determinism).
constexpr int kMoves[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};

std::string describe(const OccupancyGrid& g, Cell c) {
  const Point2 p = g.centre(c);
  std::ostringstream s;
  s << "cell (" << c.col << ", " << c.row << ") at (" << p.x << ", " << p.y << ")";
  return s.str();
}

std::string describe(Point2 p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

}  // namespace

PathPlanner::PathPlanner(const OccupancyGrid& grid) : grid_(&grid) {}

PlanResult PathPlanner::plan(Cell start, Cell goal) {
  const OccupancyGrid& g = *grid_;
  PlanResult result;
  if (!g.contains(start)) {
    result.reason = "start " + describe(g, start) + " lies outside the grid";
    return result;
  }
  if (!g.contains(goal)) {
    result.reason = "goal " + describe(g, goal) + " lies outside the grid";
    return result;
  }
  if (g.closed(start)) {
    result.reason = "start " + describe(g, start) +
                    " is closed (in an obstacle or a wall, or nearer to one than the footprint radius)";
    return result;
  }
  if (g.closed(goal)) {
    result.reason = "goal " + describe(g, goal) +
                    " is closed (in an obstacle or a wall, or nearer to one than the footprint radius)";
    return result;
  }

  const std::size_t n = static_cast<std::size_t>(g.cols()) * static_cast<std::size_t>(g.rows());
  cost_.assign(n, kInf);
  parent_.assign(n, -1);
  done_.assign(n, 0);
  heap_.clear();
  const double cs = g.cellSize();
  const double diagonal = std::numbers::sqrt2 * cs;
  auto heuristic = [&](Cell c) { return cs * std::hypot(c.col - goal.col, c.row - goal.row); };
  // Min-heap on f; equal f: the earlier insertion first.
  auto later = [](const Node& a, const Node& b) { return a.f > b.f || (a.f == b.f && a.order > b.order); };
  int order = 0;

  const int startIndex = g.index(start), goalIndex = g.index(goal);
  cost_[startIndex] = 0.0;
  heap_.push_back({heuristic(start), order++, startIndex});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Node node = heap_.back();
    heap_.pop_back();
    if (done_[node.cell]) continue;  // a stale entry: the cell was reached more cheaply before
    done_[node.cell] = 1;
    ++result.expanded;
    if (node.cell == goalIndex) break;
    const Cell here = g.cellOf(node.cell);
    for (const auto& m : kMoves) {
      const Cell next{here.col + m[0], here.row + m[1]};
      if (g.closed(next)) continue;
      const bool isDiagonal = m[0] != 0 && m[1] != 0;
      // No corner cutting: a diagonal step needs both cells it passes between to be open.
      if (isDiagonal && (g.closed({here.col + m[0], here.row}) || g.closed({here.col, here.row + m[1]})))
        continue;
      const int ni = g.index(next);
      if (done_[ni]) continue;
      const double c = cost_[node.cell] + (isDiagonal ? diagonal : cs);
      if (c < cost_[ni]) {
        cost_[ni] = c;
        parent_[ni] = node.cell;
        heap_.push_back({c + heuristic(next), order++, ni});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }

  if (!done_[goalIndex]) {
    result.reason = "goal " + describe(g, goal) + " cannot be reached from start " + describe(g, start) +
                    ": no open route (explored " + std::to_string(result.expanded) + " cells)";
    return result;
  }
  for (int i = goalIndex; i != -1; i = parent_[i]) result.cells.push_back(g.cellOf(i));
  std::reverse(result.cells.begin(), result.cells.end());
  result.points.reserve(result.cells.size());
  for (const Cell& c : result.cells) result.points.push_back(g.centre(c));
  result.length = cost_[goalIndex];
  result.found = true;
  return result;
}

PlanResult planOnArena(const arena::Arena& arena, Point2 start, Point2 goal, const PlanOptions& options) {
  auto inside = [&](Point2 p) {
    return std::abs(p.x) <= arena.sizeX / 2.0 && std::abs(p.y) <= arena.sizeY / 2.0;
  };
  PlanResult result;
  if (!inside(start)) {
    result.reason = "start " + describe(start) + " lies outside the arena";
    return result;
  }
  if (!inside(goal)) {
    result.reason = "goal " + describe(goal) + " lies outside the arena";
    return result;
  }
  const OccupancyGrid grid = OccupancyGrid::fromArena(arena, options.cellSize, options.footprintRadius);
  // A point exactly on the far arena edge belongs to the last cell, not one past it.
  auto cellOf = [&](Point2 p) {
    Cell c = grid.cellAt(p.x, p.y);
    c.col = std::clamp(c.col, 0, grid.cols() - 1);
    c.row = std::clamp(c.row, 0, grid.rows() - 1);
    return c;
  };
  PathPlanner planner(grid);
  return planner.plan(cellOf(start), cellOf(goal));
}

std::vector<Point2> routeOf(const PlanResult& path, Point2 start, Point2 goal) {
  std::vector<Point2> route;
  route.reserve(path.points.size() + 2);
  route.push_back(start);
  for (std::size_t i = 1; i + 1 < path.points.size(); ++i) route.push_back(path.points[i]);
  route.push_back(goal);
  return route;
}

Polyline::Polyline(std::vector<Point2> points) : points_(std::move(points)) {
  if (points_.empty()) throw Error("polyline: needs at least one point");
  cumulative_.reserve(points_.size());
  cumulative_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() +
                          std::hypot(points_[i].x - points_[i - 1].x, points_[i].y - points_[i - 1].y));
  }
}

Point2 Polyline::at(double s) const {
  if (points_.empty()) return {};
  if (!(s > 0.0)) return points_.front();
  if (s >= length()) return points_.back();
  // First point whose arc length exceeds s; the point lies on the segment ending there.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin());
  const double segment = cumulative_[i] - cumulative_[i - 1];
  const double u = segment > 0.0 ? (s - cumulative_[i - 1]) / segment : 0.0;
  return {points_[i - 1].x + u * (points_[i].x - points_[i - 1].x),
          points_[i - 1].y + u * (points_[i].y - points_[i - 1].y)};
}

}  // namespace recolab::planning
