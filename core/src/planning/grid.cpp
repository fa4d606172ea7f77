// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/planning/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace recolab::planning {

namespace {

// Slack for "strictly overlapping" and for sizes that are whole multiples of the cell (4.0 / 0.05 must be
// 80 cells, not 81): far below any meaningful length, far above rounding error.
constexpr double kGeomEps = 1e-9;

}  // namespace

OccupancyGrid::OccupancyGrid(int cols, int rows, double cellSize, double originX, double originY)
    : cols_(cols), rows_(rows), cellSize_(cellSize), originX_(originX), originY_(originY) {
  if (cols < 1 || rows < 1) throw Error("occupancy grid: needs at least 1 x 1 cells");
  if (!(cellSize > 0.0)) throw Error("occupancy grid: cell size must be greater than 0");
  closed_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), 0);
}

OccupancyGrid OccupancyGrid::fromArena(const arena::Arena& arena, double cellSize, double footprintRadius) {
  if (!(cellSize > 0.0))
    throw Error("planning grid: cell size must be greater than 0, got " + std::to_string(cellSize));
  if (!(footprintRadius >= 0.0)) {
    throw Error("planning grid: footprint radius must be at least 0, got " + std::to_string(footprintRadius));
  }
  const double colsExact = std::ceil(arena.sizeX / cellSize - kGeomEps);
  const double rowsExact = std::ceil(arena.sizeY / cellSize - kGeomEps);
  if (colsExact * rowsExact > static_cast<double>(kMaxCells)) {
    throw Error("planning grid: arena " + std::to_string(arena.sizeX) + " x " + std::to_string(arena.sizeY) +
                " m in cells of " + std::to_string(cellSize) + " m would need more than " +
                std::to_string(kMaxCells) + " cells");
  }
  OccupancyGrid g(std::max(1, static_cast<int>(colsExact)), std::max(1, static_cast<int>(rowsExact)),
                  cellSize, -arena.sizeX / 2.0, -arena.sizeY / 2.0);
  // Cells reaching past the arena edge lie (partly) in the wall.
  for (int r = 0; r < g.rows_; ++r) {
    for (int c = 0; c < g.cols_; ++c) {
      if ((c + 1) * cellSize > arena.sizeX + kGeomEps || (r + 1) * cellSize > arena.sizeY + kGeomEps) {
        g.setClosed({c, r});
      }
    }
  }
  for (const auto& o : arena.obstacles) g.closeObstacle(o);
  if (footprintRadius > 0.0) return g.inflated(footprintRadius, true);
  return g;
}

void OccupancyGrid::setClosed(Cell c, bool isClosed) {
  if (contains(c)) closed_[index(c)] = isClosed ? 1 : 0;
}

void OccupancyGrid::closeObstacle(const arena::Obstacle& o) {
  // Separating-axis test between each axis-aligned cell square and the rotated box: the two overlap unless
  // their projections are disjoint (or merely touch) on one of the four face normals.
  const double co = std::cos(o.yaw), so = std::sin(o.yaw);
  const double ac = std::abs(co), as = std::abs(so);
  const double hx = o.sizeX / 2.0, hy = o.sizeY / 2.0;
  const double h = cellSize_ / 2.0;
  const double boxHalfX = hx * ac + hy * as;  // the box's half extent along world x
  const double boxHalfY = hx * as + hy * ac;  // ... along world y
  const double cellHalfRot = h * (ac + as);   // the cell's half extent along the box's axes

  const Cell lo = cellAt(o.x - boxHalfX, o.y - boxHalfY);
  const Cell hi = cellAt(o.x + boxHalfX, o.y + boxHalfY);
  for (int r = std::max(0, lo.row); r <= std::min(rows_ - 1, hi.row); ++r) {
    for (int c = std::max(0, lo.col); c <= std::min(cols_ - 1, hi.col); ++c) {
      const Point2 p = centre({c, r});
      const double dx = p.x - o.x, dy = p.y - o.y;
      const bool overlapX = std::abs(dx) < h + boxHalfX - kGeomEps;
      const bool overlapY = std::abs(dy) < h + boxHalfY - kGeomEps;
      const bool overlapU = std::abs(co * dx + so * dy) < hx + cellHalfRot - kGeomEps;
      const bool overlapV = std::abs(-so * dx + co * dy) < hy + cellHalfRot - kGeomEps;
      if (overlapX && overlapY && overlapU && overlapV) closed_[index({c, r})] = 1;
    }
  }
}

int OccupancyGrid::closedCount() const {
  return static_cast<int>(std::count(closed_.begin(), closed_.end(), std::uint8_t{1}));
}

Cell OccupancyGrid::cellAt(double x, double y) const {
  return {static_cast<int>(std::floor((x - originX_) / cellSize_)),
          static_cast<int>(std::floor((y - originY_) / cellSize_))};
}

Point2 OccupancyGrid::centre(Cell c) const {
  return {originX_ + (c.col + 0.5) * cellSize_, originY_ + (c.row + 0.5) * cellSize_};
}

OccupancyGrid OccupancyGrid::inflated(double radius, bool edgeIsWall) const {
  OccupancyGrid out = *this;
  if (!(radius > 0.0)) return out;
  const double cs = cellSize_;
  const double r2 = radius * radius;
  // Distance from a cell centre to the square of a cell (dc, dr) away: the centre-to-square gap per axis.
  auto gap = [cs](int d) { return std::max(0.0, std::abs(d) * cs - cs / 2.0); };
  const int reach = static_cast<int>(std::ceil(radius / cs + 0.5));
  std::vector<Cell> stamp;
  for (int dr = -reach; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      const double gx = gap(dc), gy = gap(dr);
      if (gx * gx + gy * gy < r2) stamp.push_back({dc, dr});
    }
  }
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      if (!closed_[index({c, r})]) continue;
      for (const Cell& d : stamp) out.setClosed({c + d.col, r + d.row});
    }
  }
  if (edgeIsWall) {
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < cols_; ++c) {
        const double toEdge =
            std::min({(c + 0.5) * cs, (cols_ - c - 0.5) * cs, (r + 0.5) * cs, (rows_ - r - 0.5) * cs});
        if (toEdge < radius) out.closed_[index({c, r})] = 1;
      }
    }
  }
  return out;
}

std::optional<Cell> OccupancyGrid::nearestOpen(Cell c, int maxRing) const {
  std::optional<Cell> best;
  long long bestD2 = std::numeric_limits<long long>::max();
  auto consider = [&](Cell k) {
    if (closed(k)) return;
    const long long dc = k.col - c.col, dr = k.row - c.row;
    const long long d2 = dc * dc + dr * dr;
    if (d2 < bestD2 || (d2 == bestD2 && (k.row < best->row || (k.row == best->row && k.col < best->col)))) {
      bestD2 = d2;
      best = k;
    }
  };
  for (int ring = 0; ring <= maxRing; ++ring) {
    // Every cell on ring k is at least k cells away: once k² exceeds the best, nothing further can win.
    if (best && static_cast<long long>(ring) * ring > bestD2) break;
    if (ring == 0) {
      consider(c);
      continue;
    }
    for (int d = -ring; d <= ring; ++d) {
      consider({c.col + d, c.row - ring});
      consider({c.col + d, c.row + ring});
      if (d != -ring && d != ring) {
        consider({c.col - ring, c.row + d});
        consider({c.col + ring, c.row + d});
      }
    }
  }
  return best;
}

std::string OccupancyGrid::toAscii(const std::vector<Cell>& marks) const {
  std::string s;
  s.reserve(static_cast<std::size_t>((cols_ + 1) * rows_));
  std::vector<std::uint8_t> marked(closed_.size(), 0);
  for (const Cell& m : marks)
    if (contains(m)) marked[index(m)] = 1;
  for (int r = rows_ - 1; r >= 0; --r) {
    for (int c = 0; c < cols_; ++c) {
      const int i = index({c, r});
      s += marked[i] ? '*' : (closed_[i] ? '#' : '.');
    }
    s += '\n';
  }
  return s;
}

}  // namespace recolab::planning
