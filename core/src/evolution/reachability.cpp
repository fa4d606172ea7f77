// SPDX-License-Identifier: GPL-3.0-or-later
#include "evolution/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "recolab/body/parts.hpp"

namespace recolab::evolution::detail {

namespace {
// The smallest robot is a lone core: anything narrower than the brick cannot be passed.
constexpr double kMinRobotHalfWidth = body::dims::kBrickSize / 2.0;
}  // namespace

std::optional<std::string> unreachableReason(const arena::Arena& arena, const arena::Pose2& start,
                                             const arena::Goal& goal, double cellSize) {
  const int nx = std::max(1, static_cast<int>(std::floor(arena.sizeX / cellSize)));
  const int ny = std::max(1, static_cast<int>(std::floor(arena.sizeY / cellSize)));
  const double dx = arena.sizeX / nx, dy = arena.sizeY / ny;
  auto centreX = [&](int i) { return -arena.sizeX / 2.0 + (i + 0.5) * dx; };
  auto centreY = [&](int j) { return -arena.sizeY / 2.0 + (j + 0.5) * dy; };
  std::vector<unsigned char> open(static_cast<std::size_t>(nx) * ny, 1);
  auto at = [&](int i, int j) -> unsigned char& { return open[static_cast<std::size_t>(j) * nx + i]; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = centreX(i), y = centreY(j);
      bool free = std::abs(x) <= arena.sizeX / 2.0 - kMinRobotHalfWidth &&
                  std::abs(y) <= arena.sizeY / 2.0 - kMinRobotHalfWidth;
      for (const auto& o : arena.obstacles)
        free = free && !arena::insideObstacle(o, x, y, kMinRobotHalfWidth);
      at(i, j) = free ? 1 : 0;
    }
  }
  auto cellOf = [&](double x, double y) {
    const int i = std::clamp(static_cast<int>(std::floor((x + arena.sizeX / 2.0) / dx)), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((y + arena.sizeY / 2.0) / dy)), 0, ny - 1);
    return std::pair{i, j};
  };
  const auto [si, sj] = cellOf(start.x, start.y);
  if (!at(si, sj)) return "the start lies inside or against an obstacle or wall";

  // Flood fill from the start; the goal counts as reached when an open cell lies within its radius.
  const double reach = std::max(goal.radius, std::max(dx, dy));
  std::vector<unsigned char> seen(open.size(), 0);
  std::deque<std::pair<int, int>> queue{{si, sj}};
  seen[static_cast<std::size_t>(sj) * nx + si] = 1;
  while (!queue.empty()) {
    const auto [i, j] = queue.front();
    queue.pop_front();
    if (std::hypot(centreX(i) - goal.x, centreY(j) - goal.y) <= reach) return std::nullopt;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= nx || b >= ny) continue;
        if (!at(a, b)) continue;
        if (di != 0 && dj != 0 && (!at(i + di, j) || !at(i, j + dj))) continue;  // no corner cutting
        auto& s = seen[static_cast<std::size_t>(b) * nx + a];
        if (s) continue;
        s = 1;
        queue.emplace_back(a, b);
      }
    }
  }
  return "obstacles enclose it (no free path for even a lone core brick on a " + std::to_string(cellSize) +
         " m grid)";
}

}  // namespace recolab::evolution::detail
