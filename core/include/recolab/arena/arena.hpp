// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Arenas: the flat world a robot is judged in (SPEC §7 schema). Metres and degrees in files;
/// metres and radians in memory. The arena is centred at (0,0); walls stand just outside `size`.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recolab/common/json.hpp"
#include "recolab/common/range.hpp"

namespace recolab::arena {

struct Pose2 {
  double x = 0.0, y = 0.0;  ///< m
  double yaw = 0.0;         ///< rad
  bool operator==(const Pose2&) const = default;
};

struct Goal {
  std::string name;
  double x = 0.0, y = 0.0;  ///< m
  double radius = 0.1;      ///< m: reached when the core is within this distance
  bool operator==(const Goal&) const = default;
};

/// A box obstacle standing on the floor.
struct Obstacle {
  double x = 0.0, y = 0.0;                       ///< centre, m
  double sizeX = 0.1, sizeY = 0.1, sizeZ = 0.2;  ///< full extents before yaw, m
  double yaw = 0.0;                              ///< rad
  bool operator==(const Obstacle&) const = default;
};

struct Light {
  double x = 0.0, y = 0.0, z = 0.3;  ///< m
  double intensity = 1.0;
  bool operator==(const Light&) const = default;
};

struct Arena {
  std::string name = "arena";
  double sizeX = 4.0, sizeY = 4.0;                 ///< m
  double wallHeight = 0.15, wallThickness = 0.05;  ///< m; height 0 = no walls
  double friction = 1.0;
  std::vector<Pose2> starts{Pose2{}};  ///< first is the default start
  std::vector<Goal> goals;
  std::vector<Obstacle> obstacles;
  std::vector<Light> lights;
  Json extra = Json::object();  ///< unknown top-level fields, kept on save
  bool operator==(const Arena&) const = default;

  const Pose2& start() const { return starts.front(); }
  const Goal* findGoal(const std::string& name) const;
};

/// A number of the arena file, described once: where it stands, its unit, the values the file may give it
/// and its default. The reader checks the range (errors name the field), the arena editor's fields take
/// it, and docs/formats.md's arena table is checked against it (tests/core/arena/arena_test.cpp).
struct ArenaNumber {
  std::string_view pointer;            ///< "/wall/height"; "/goals/*/radius": that of every entry of the list
  std::string_view unit;               ///< "m", or empty
  ValueRange range;                    ///< the values the file may give it (a size is greater than 0)
  std::optional<double> defaultValue;  ///< a default-constructed Arena's (Goal's, Light's); none: required
  std::string_view meaning;            ///< a few words
};

/// Every number of the arena file that has a range or a default of its own (positions and yaws have
/// neither: a start or goal lies inside the arena).
const std::vector<ArenaNumber>& arenaNumbers();
/// The table's entry for `pointer` (std::out_of_range if there is none).
const ArenaNumber& arenaNumber(std::string_view pointer);

/// Decodes/encodes the SPEC §7 schema; errors name the field. Validates sizes (> 0), radius (> 0),
/// and that goals and starts lie inside the arena.
Arena arenaFromJson(const JsonCursor& cursor);
Json toJson(const Arena& arena);
Arena loadArena(const std::filesystem::path& file);
void saveArena(const std::filesystem::path& file, const Arena& arena);

/// A goal given by name ("A") or as "X,Y" (radius 0.1); throws Error if neither.
Goal parseGoal(const std::string& text, const Arena& arena);

/// True if (x, y) lies inside obstacle `o` grown by `margin` (m).
bool insideObstacle(const Obstacle& o, double x, double y, double margin = 0.0);

/// Why a robot's core at (x, y) cannot have got there inside the walled arena `a`: it lies more than 0.1 m
/// beyond the walls' outer faces (it went through them). nullopt when it is inside, or the arena has no
/// walls (height 0).
std::optional<std::string> outsideWalls(const Arena& a, double x, double y);

}  // namespace recolab::arena
