// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file RoboGen's older text robot format (.txt): a converter to RoboGen's robot JSON message, which then
/// goes through robotFromRobogenJson like any RoboGen JSON file. docs/formats.md describes the format.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "recolab/common/json.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::robot {

/// The converted robot, plus where each element came from.
// NOLINTNEXTLINE(bugprone-exception-escape): its implicit move moves a Json and a map, neither throws.
struct RobogenTextRobot {
  /// {"id": 1, "body": {"part": [..], "connection": [..]}, "brain": {"neuron": [..], "connection": [..]}},
  /// in the order RoboGen serialises it (parts depth-first by slot, neurons and connections sorted by id);
  /// parametric parts' `evolvableParam` values are in RoboGen units (metres, degrees) as in the text.
  Json message;
  /// 1-based line of the text that defined each part, body connection, neuron and brain connection, keyed
  /// by JSON pointer ("/body/part/3", "/brain/connection/17"); implicit neurons map to their part's line.
  std::map<std::string, int> lineOf;
};

/// Parses RoboGen's text format. Throws Error "SOURCE:LINE: reason" on malformed input (unknown part type,
/// bad indentation, slot out of range or taken, wrong parameter count or range, unknown neuron reference,
/// lines outside the body / hidden-neuron / weight / parameter sections).
RobogenTextRobot robogenTextToJson(std::string_view text, const std::string& source);

/// robogenTextToJson, then robotFromRobogenJson; an error the JSON importer reports is re-issued with the
/// text line it comes from ("SOURCE:LINE: reason"). The robot's name is `name`.
Robot robotFromRobogenText(std::string_view text, const std::string& source,
                           const std::string& name = "robot");

/// True for a RoboGen text robot file, recognised (as RoboGen does) by its extension ".txt".
bool isRobogenTextFile(const std::filesystem::path& file);

/// Reads a RoboGen .txt robot; the name is the file's stem. Throws Error naming the file and line.
Robot loadRobogenTextRobot(const std::filesystem::path& file);

}  // namespace recolab::robot
