// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Export tests' independent truth about placement: where the simulator puts each part at t = 0, and
// RoboGen's example robots shipped with the tests.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::test {

/// tests/data/robogen/<name>/robot.json.
inline std::filesystem::path robogenRobot(const std::string& name) {
  return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen" / name / "robot.json";
}

/// A simulator link pose as an isometry in mm.
inline Eigen::Isometry3d toIsometry(const sim::LinkPose& l) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(l.qw, l.qx, l.qy, l.qz).normalized().toRotationMatrix();
  t.translation() = 1000.0 * Eigen::Vector3d(l.px, l.py, l.pz);
  return t;
}

/// Each part's frame relative to the core (mm) as the simulator has it at t = 0 on a flat floor, one per
/// part in assembly order (its first link's pose).
inline std::vector<Eigen::Isometry3d> simulatedPartPoses(const robot::Robot& r) {
  const arena::Arena arena =
      arena::loadArena(std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen" / "flat-arena.json");
  sim::Simulation simulation(r, arena, sim::SimConfig{});
  std::vector<sim::LinkPose> links;
  simulation.linkPoses(links);
  const body::Assembly assembly = body::assemble(r.body);
  const Eigen::Isometry3d core = toIsometry(links.at(0));
  std::vector<Eigen::Isometry3d> poses;
  std::size_t link = 0;
  for (const auto& part : assembly.parts) {
    poses.push_back(core.inverse() * toIsometry(links.at(link)));
    link += part.geometry.links.size();
  }
  return poses;
}

/// The bought servo: a box of the servo's size (it is simulated, not printed).
inline bool isServoBox(const body::Box& b) {
  return (2.0 * b.halfExtents -
          Eigen::Vector3d(body::dims::kServoLength, body::dims::kServoWidth, body::dims::kServoHeight))
             .cwiseAbs()
             .maxCoeff() < 1e-12;
}

}  // namespace recolab::test
