// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Occupancy grids over an arena for path planning (SPEC §5.3, thesis Algorithm 2 lines 6–8).
///
/// The grid covers the arena rectangle exactly, from (−sizeX/2, −sizeY/2), in square cells of `cellSize`
/// metres; column index grows with x, row index with y. A cell is *closed* when the robot's centre may not
/// be there:
///  - it overlaps an obstacle (a rotated box; touching an edge is not overlapping), or reaches past the
///    arena edge (the walls stand just outside the arena, so a cell that sticks out is in the wall);
///  - after inflation by the robot's footprint radius r: an open cell becomes closed when its centre lies
///    closer than r to the square of a closed cell, or closer than r to the arena edge. So a passage
///    narrower than 2r closes completely, and every open cell centre keeps at least r of clearance from
///    the rasterised obstacles and the walls.
/// Obstacle height is ignored: every obstacle blocks.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"

namespace recolab::planning {

/// A point on the floor, m.
struct Point2 {
  double x = 0.0, y = 0.0;
  bool operator==(const Point2&) const = default;
};

/// A grid cell: column (x) and row (y).
struct Cell {
  int col = 0, row = 0;
  bool operator==(const Cell&) const = default;
};

/// Default A* cell, m (the thesis's 5 cm: the smallest obstacle size).
inline constexpr double kDefaultCellSize = 0.05;

class OccupancyGrid {
 public:
  /// An all-open grid of cols × rows cells of `cellSize` m whose lower-left corner is (originX, originY).
  /// Throws Error if cols or rows < 1 or cellSize <= 0.
  OccupancyGrid(int cols, int rows, double cellSize, double originX = 0.0, double originY = 0.0);

  /// The arena rasterised as described in the file comment, then inflated by `footprintRadius` (m).
  /// Throws Error if cellSize <= 0, footprintRadius < 0, or the grid would exceed kMaxCells.
  static OccupancyGrid fromArena(const arena::Arena& arena, double cellSize = kDefaultCellSize,
                                 double footprintRadius = 0.0);

  /// Largest grid fromArena builds (a guard against a typo like cell 0.00001).
  static constexpr std::int64_t kMaxCells = 16'000'000;

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double cellSize() const { return cellSize_; }
  Point2 origin() const { return {originX_, originY_}; }

  bool contains(Cell c) const { return c.col >= 0 && c.row >= 0 && c.col < cols_ && c.row < rows_; }
  /// Closed, or outside the grid.
  bool closed(Cell c) const { return !contains(c) || closed_[index(c)] != 0; }
  void setClosed(Cell c, bool isClosed = true);
  /// Closes every cell whose square overlaps `o` (strictly: touching an edge does not close).
  void closeObstacle(const arena::Obstacle& o);
  /// Number of closed cells.
  int closedCount() const;

  /// The cell containing (x, y) (may lie outside the grid; check contains()).
  Cell cellAt(double x, double y) const;
  /// Centre of a cell, m.
  Point2 centre(Cell c) const;

  /// A copy with the closed region grown by `radius` m (see the file comment). The grid edge counts as a
  /// wall when `edgeIsWall` (true for arenas).
  OccupancyGrid inflated(double radius, bool edgeIsWall = true) const;

  /// The open cell nearest (by centre distance) to `c`, searching square rings out to `maxRing` cells;
  /// `c` itself if open. Ties go to the lower row, then the lower column, so the answer is deterministic.
  std::optional<Cell> nearestOpen(Cell c, int maxRing) const;

  /// One text line per row, top row (largest y) first: '#' closed, '.' open; `marks` drawn as '*'.
  std::string toAscii(const std::vector<Cell>& marks = {}) const;

  int index(Cell c) const { return c.row * cols_ + c.col; }
  Cell cellOf(int index) const { return {index % cols_, index / cols_}; }

  bool operator==(const OccupancyGrid&) const = default;

 private:
  int cols_ = 0, rows_ = 0;
  double cellSize_ = kDefaultCellSize;
  double originX_ = 0.0, originY_ = 0.0;
  std::vector<std::uint8_t> closed_;
};

}  // namespace recolab::planning
