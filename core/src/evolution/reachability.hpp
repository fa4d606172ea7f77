// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Pre-run check that a goal can be reached at all: a flood fill over the arena's occupancy grid. This is
// deliberately independent of the A* fitness (planning/): it only answers "is there any path for the
// smallest possible robot", so an experiment with an enclosed goal fails before any work starts.

#include <optional>
#include <string>

#include "recolab/arena/arena.hpp"

namespace recolab::evolution::detail {

/// Why `goal` cannot be reached from `start` on a grid of `cellSize` (m), obstacles and walls grown by the
/// half-width of a lone core brick; nullopt if a path exists. 8-connected, no corner cutting.
std::optional<std::string> unreachableReason(const arena::Arena& arena, const arena::Pose2& start,
                                             const arena::Goal& goal, double cellSize);

}  // namespace recolab::evolution::detail
