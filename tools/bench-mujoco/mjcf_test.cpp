// SPDX-License-Identifier: GPL-3.0-or-later
// The MJCF generator without MuJoCo: counts, masses and the composed body frames of the written XML, read
// back with a few regular expressions, against the parts table and the simulator's own model.

#include "mjcf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <regex>
#include <set>
#include <sstream>

#include "core/sim/sim_helpers.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::bench {
namespace {

using body::PartType;
using Eigen::Isometry3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using namespace recolab::test;

int count(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

std::vector<double> numbers(const std::string& s) {
  std::istringstream in(s);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

// Every <body name="bN" pos=".." quat=".."> with its nesting, composed into world frames.
std::vector<Isometry3d> worldFrames(const std::string& xml) {
  const std::regex tag(R"re(<body name="b(\d+)" pos="([^"]*)" quat="([^"]*)">|</body>)re");
  std::vector<Isometry3d> frames, stack{Isometry3d::Identity()};
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (m.str(0) == "</body>") {
      stack.pop_back();
      continue;
    }
    const auto p = numbers(m.str(2)), q = numbers(m.str(3));
    Isometry3d local = Isometry3d::Identity();
    local.translation() = Vector3d(p[0], p[1], p[2]);
    local.linear() = Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    const auto index = static_cast<std::size_t>(std::stoi(m.str(1)));
    if (frames.size() <= index) frames.resize(index + 1, Isometry3d::Identity());
    frames[index] = stack.back() * local;
    stack.push_back(frames[index]);
  }
  return frames;
}

TEST(Mjcf, CoreWithOneServoMatchesThePartsTable) {
  using namespace body::dims;
  const body::Body b =
      bodyWith({part("H", PartType::ActiveHinge, 0, 0, {part("F", PartType::FixedBrick, 0)})});
  const sim::detail::RobotModel model =
      sim::detail::buildRobotModel(b, sim::detail::PoseSource::RobogenFloat);
  const arena::Arena arena = emptyArena();
  const sim::SimConfig config;
  const Mjcf out = writeMjcf(model, startFrame(model, arena, config), arena, config, {});
  EXPECT_EQ(out.bodies, 2);
  EXPECT_EQ(out.joints, 1);
  EXPECT_EQ(count(out.xml, "<body "), 2);
  EXPECT_EQ(count(out.xml, "<freejoint"), 1);
  EXPECT_EQ(count(out.xml, R"(type="hinge")"), 1);
  EXPECT_EQ(count(out.xml, "<velocity "), 1);
  // Core, hinge (two plates, frame, servo) and brick, from the parts table.
  const double mass = kCoreMass + 2 * kHingeSlotMass + kFrameMass + kServoMass + kBrickMass;
  EXPECT_NEAR(out.mass, mass, 1e-12);
  // Boxes: core 1, hinge 4, brick 1; every one a robot geom.
  EXPECT_EQ(out.geomPart.size(), 6u);
  EXPECT_EQ(count(out.xml, R"(<geom name="g\d+" type="box")"), 6);
  // The servo's torque limit and the time step reach the file.
  std::smatch range;
  ASSERT_TRUE(std::regex_search(out.xml, range, std::regex(R"re(forcerange="([^"]*)")re")));
  const auto limits = numbers(range.str(1));
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_DOUBLE_EQ(limits[0], -0.17658);
  EXPECT_DOUBLE_EQ(limits[1], 0.17658);
  EXPECT_NE(out.xml.find("timestep=\"0.005"), std::string::npos);
}

TEST(Mjcf, StarfishBodiesSitWhereTheSimulatorPutsThem) {
  const robot::Robot r =
      robot::loadRobot(std::string(RECOLAB_SOURCE_DIR) + "/tests/data/robogen/walkingStarfish/robot.json");
  const sim::detail::RobotModel model =
      sim::detail::buildRobotModel(r.body, sim::detail::PoseSource::RobogenFloat);
  const arena::Arena arena = emptyArena();
  const sim::SimConfig config;
  const Isometry3d start = startFrame(model, arena, config);
  const Mjcf out = writeMjcf(model, start, arena, config, {});
  EXPECT_EQ(out.bodies, 9);  // the core and the far sides of 8 hinges
  EXPECT_EQ(count(out.xml, R"(type="hinge")"), 8);
  EXPECT_EQ(count(out.xml, "<velocity "), 8);
  EXPECT_NEAR(out.mass, body::assemble(r.body).mass(), 1e-12);
  // Nested relative frames compose to the model's body frames placed at the start.
  const auto frames = worldFrames(out.xml);
  ASSERT_EQ(frames.size(), model.bodies.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Isometry3d expected = start * model.bodies[i].pose;
    EXPECT_LT((frames[i].translation() - expected.translation()).norm(), 1e-12) << "body " << i;
    EXPECT_LT((frames[i].linear() - expected.linear()).norm(), 1e-12) << "body " << i;
  }
  // The lowest box starts config.startHeight above the floor.
  EXPECT_NEAR(start.translation().z() + model.minZ, config.startHeight, 1e-15);
  // Explicit pairs never join two boxes of one part.
  const std::regex pair(R"re(<pair geom1="g(\d+)" geom2="g(\d+)")re");
  int pairs = 0;
  for (auto it = std::sregex_iterator(out.xml.begin(), out.xml.end(), pair); it != std::sregex_iterator();
       ++it) {
    ++pairs;
    EXPECT_NE(out.geomPart[static_cast<std::size_t>(std::stoi(it->str(1)))],
              out.geomPart[static_cast<std::size_t>(std::stoi(it->str(2)))]);
  }
  EXPECT_EQ(pairs, out.pairs);
  EXPECT_GT(pairs, 0);
}

TEST(Mjcf, WithoutSelfCollisionRobotBoxesMeetOnlyTheArena) {
  const body::Body b = bodyWith({part("H", PartType::ActiveHinge, 0), part("G", PartType::ActiveHinge, 2)});
  const sim::detail::RobotModel model =
      sim::detail::buildRobotModel(b, sim::detail::PoseSource::RobogenFloat);
  const arena::Arena arena = emptyArena();
  sim::SimConfig config;
  config.selfCollision = false;
  const Mjcf out = writeMjcf(model, startFrame(model, arena, config), arena, config, {});
  EXPECT_EQ(out.pairs, 0);
  EXPECT_EQ(out.xml.find("<contact>"), std::string::npos);
  EXPECT_EQ(count(out.xml, R"(contype="1" conaffinity="2")"), static_cast<int>(out.geomPart.size()));
}

TEST(Mjcf, WrongNumberOfGainsIsAnError) {
  const body::Body b = bodyWith({part("H", PartType::ActiveHinge, 0)});
  const sim::detail::RobotModel model =
      sim::detail::buildRobotModel(b, sim::detail::PoseSource::RobogenFloat);
  const arena::Arena arena = emptyArena();
  MjcfOptions options;
  options.kv = {1.0, 2.0};
  EXPECT_THROW(writeMjcf(model, Isometry3d::Identity(), arena, sim::SimConfig{}, options), Error);
}

}  // namespace
}  // namespace recolab::bench
