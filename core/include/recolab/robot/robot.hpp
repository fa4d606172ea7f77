// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file A robot: body + brain + where it came from. ReCoLab's own JSON format and RoboGen's.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/brain/brain.hpp"

namespace recolab::robot {

struct Provenance {
  std::uint64_t id = 0;                ///< robot id within a run (0 outside a run)
  std::vector<std::uint64_t> parents;  ///< parent ids (0, 1 or 2)
  int generation = 0;                  ///< birth generation
  std::vector<std::string> operators;  ///< variation operators applied ("node_insertion", "brain", ...)
  std::string origin;                  ///< "random", "file", "mutation", "crossover", "learned", ...
  bool operator==(const Provenance&) const = default;
};

Json provenanceToJson(const Provenance& p);
Provenance provenanceFromJson(const JsonCursor& c);

struct Robot {
  std::string name = "robot";
  body::Body body;
  brain::BrainGenome brain;
  Provenance provenance;
  bool operator==(const Robot&) const = default;
};

/// Settings for random robots.
struct RandomRobotConfig {
  int minParts = 2;
  int maxParts = 10;
  brain::BrainKind brain = brain::BrainKind::Recurrent;
  body::BodyConstraints constraints;
  brain::BrainMutationConfig brainConfig;
  body::BodyModel bodyModel = body::BodyModel::Robogen;
};
Robot randomRobot(Rng& rng, const RandomRobotConfig& config);

/// Body constraints, brain structure, and brain-body match; nullopt if valid.
std::optional<std::string> checkRobot(const Robot& robot, const body::BodyConstraints& constraints);

/// ReCoLab JSON: {"format":"recolab-robot","version":1,"name":..,"body":..,"brain":..,"provenance":..}.
Json toJson(const Robot& robot);
Robot robotFromJson(const JsonCursor& cursor);

/// RoboGen's robot JSON (protobuf schema as JSON, SPEC §9; docs/formats.md). RoboGen's planar core faces
/// LEFT 0, RIGHT 1, FRONT 2, BACK 3 are ReCoLab's core slots 2, 0, 3, 1 (-x, +x, -y, +y); a fixed brick's
/// RoboGen faces 1, 3, 2 are its slots 0, 1, 2; a hinge's or parametric joint's child slot is RoboGen slot 1;
/// every part hangs from its RoboGen slot 0. Parametric-joint parameters are in RoboGen's units (length m,
/// tilt and rotation in degrees; rotation 0). Neurons are reordered into ReCoLab's canonical order on
/// import. Export writes RoboGen's fields only (its reader refuses others), so a robot's name, brain kind
/// and provenance are not exported; a "recolab" object written by ReCoLab 0.1 is still read on import.
Json toRobogenJson(const Robot& robot);
Robot robotFromRobogenJson(const JsonCursor& cursor);
/// True if `j` looks like RoboGen's format (has body.part).
bool isRobogenJson(const Json& j);

/// Loads either format (detected); throws Error/FieldError naming the file and field. Does not check
/// constraints (use checkRobot).
Robot loadRobot(const std::filesystem::path& file);
void saveRobot(const std::filesystem::path& file, const Robot& robot);
void saveRobogenRobot(const std::filesystem::path& file, const Robot& robot);

}  // namespace recolab::robot
