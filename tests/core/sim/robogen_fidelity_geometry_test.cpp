// SPDX-License-Identifier: GPL-3.0-or-later
// Golden fidelity tests of the geometry: every robot recorded from RoboGen (tests/data/robogen, see its
// README.md) is built where RoboGen builds it (part roots, hinge axes at t = 0), also those with the part
// types beyond hinges, bricks, bars and sensors (tests/data/robogen-parts: wheels, whegs, rotators, the
// IMU-less core), and the self-intersection check agrees with RoboGen's on the recorded and on the rejected
// robots. Their motion is tested in robogen_fidelity_test.cpp.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/body/robogen_build.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/robogen_reference.hpp"

namespace recolab::sim {
namespace {

using namespace recolab::test;

// ---- Thresholds -------------------------------------------------------------------------------------------

// Physics revision 9 on (RoboGen's float build emulated: sim.partPlacement "robogen"): part roots of
// all 95 robots where geom.txt has them to its print (1 um; the exact layout of revision 8 left them up to
// 0.28 mm off), those of the robots with rotational parts (exact layout) within 0.3 mm; hinge axes within
// 0.1 degrees (geom.txt's 6 decimals).
constexpr double kRootToleranceM = 0.001;         // part roots at t = 0: the target
constexpr double kEmulatedRootToleranceM = 5e-6;  // part roots of a body whose float build is emulated
constexpr double kAxisToleranceDeg = 1.0;         // hinge axes at t = 0

// ---- Helpers ----------------------------------------------------------------------------------------------

// Angle between two lines (axes compared up to sign), degrees.
double lineAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return degrees(std::acos(c));
}

// ---- 1. Geometry at t = 0 ---------------------------------------------------------------------------------

// Every robot of `set` is built where RoboGen builds it; `minRobots` guards against a truncated index.
// `emulated` counts those whose float build is emulated (held to kEmulatedRootToleranceM).
void expectBuiltAsRobogen(const std::string& set, std::size_t minRobots, std::size_t& emulated) {
  emulated = 0;
  const auto index = readIndex(set);
  ASSERT_GE(index.size(), minRobots);
  SimConfig still;
  still.holdSteps = 0;  // the robot as placed, before any physics step (as geom.txt)
  double worstRoot = 0.0, worstAxis = 0.0;
  for (const auto& row : index) {
    SCOPED_TRACE(row.name);
    const robot::Robot robot = robot::loadRobot(dataDir(set) / row.name / "robot.json");
    EXPECT_EQ(robot.body.model, body::BodyModel::Robogen);
    if (body::robogenBuildEmulated(robot.body)) ++emulated;
    const RobogenGeometry ref = readGeometry(row.name, set);
    const body::Assembly assembly = body::assemble(robot.body);
    // RoboGen's body verifier accepted every recorded robot (tools/robogen/verify_body.cpp); so must ours.
    const auto overlap = body::findOverlap(assembly);
    EXPECT_FALSE(overlap.has_value()) << *overlap;
    ASSERT_EQ(assembly.parts.size(), ref.roots.size());
    ASSERT_EQ(static_cast<int>(assembly.parts.size()), row.parts);
    Simulation simulation(robot, flatArena(), still);
    std::vector<LinkPose> links;
    simulation.linkPoses(links);
    const auto roots = partRoots(assembly, links);

    std::size_t link = 0;
    int hinges = 0;
    for (std::size_t i = 0; i < assembly.parts.size(); ++i) {
      const auto& part = assembly.parts[i];
      const std::string& id = part.node->id;
      const auto it = ref.roots.find(id);
      ASSERT_NE(it, ref.roots.end()) << "part " << id << " has no P line";
      const double d = (roots[i] - it->second).norm();
      worstRoot = std::max(worstRoot, d);
      const double tolerance =
          body::robogenBuildEmulated(robot.body) ? kEmulatedRootToleranceM : kRootToleranceM;
      EXPECT_LT(d, tolerance) << "part " << id << ": root " << roots[i].transpose() << ", RoboGen "
                              << it->second.transpose();
      if (body::isMotor(part.node->type)) {
        ++hinges;
        const auto h =
            std::find_if(ref.hinges.begin(), ref.hinges.end(), [&](const auto& x) { return x.part == id; });
        ASSERT_NE(h, ref.hinges.end()) << "motor " << id << " has no J line";
        const LinkPose& l = links.at(link);
        const Eigen::Quaterniond q(l.qw, l.qx, l.qy, l.qz);
        const Eigen::Vector3d axis = q * part.geometry.jointAxis;
        const double a = lineAngleDeg(axis, h->axis);
        worstAxis = std::max(worstAxis, a);
        EXPECT_LT(a, kAxisToleranceDeg)
            << "motor " << id << ": axis " << axis.transpose() << ", RoboGen " << h->axis.transpose();
      }
      link += part.geometry.links.size();
    }
    EXPECT_EQ(hinges, static_cast<int>(ref.hinges.size()));
    EXPECT_EQ(hinges, row.motors);
  }
  std::cout << "geometry of " << index.size() << " robots (" << set << "): worst root " << worstRoot * 1000
            << " mm, worst axis " << worstAxis << " deg\n";
  ::testing::Test::RecordProperty("worst_root_mm", std::to_string(worstRoot * 1000));
  ::testing::Test::RecordProperty("worst_axis_deg", std::to_string(worstAxis));
}

TEST(RobogenFidelity, EveryRecordedRobotIsBuiltWhereRobogenBuildsIt) {
  std::size_t emulated = 0;
  expectBuiltAsRobogen(kMainSet, 30, emulated);
  EXPECT_EQ(emulated, readIndex(kMainSet).size());  // every one
}

TEST(RobogenFidelity, WheelsWhegsRotatorsAndTheImulessCoreAreBuiltWhereRobogenBuildsThem) {
  std::size_t emulated = 0;
  expectBuiltAsRobogen(kPartsSet, 7, emulated);
  EXPECT_GE(emulated, 1u);  // the IMU-less core's quadruped
}

// The robots RoboGen's verifier rejected (tests/data/robogen-rejected): ours must reject each of them too.
TEST(RobogenFidelity, RobotsRobogenRejectsAsSelfIntersectingAreRejected) {
  const auto dir = std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / "robogen-rejected";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++count;
    const robot::Robot robot = robot::loadRobot(entry.path());
    EXPECT_TRUE(body::findOverlap(body::assemble(robot.body)).has_value());
  }
  EXPECT_EQ(count, 18);
}

}  // namespace
}  // namespace recolab::sim
