// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's rotational components and its IMU-less core, against hand-computed values: wheel inertia, a car
// that rolls at the speed its motors are asked for, a wheel's floor contacts, the core without inputs, and
// the import's checks on RoboGen's fields.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "recolab/body/geometry.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "sim/floor_contact.hpp"
#include "sim/robot_model.hpp"
#include "sim_helpers.hpp"
#include "support/fixtures.hpp"

namespace recolab::sim {
namespace {

using body::PartType;
using namespace recolab::test;
namespace dims = body::dims;

// RoboGen's core slots as ReCoLab numbers them: 1 is +y (BACK), 3 is -y (FRONT), 0 is +x.
body::Body car(double radiusParam) {
  return bodyWith({part("WL", PartType::ActiveWheel, 3, 0, {}, {radiusParam}),
                   part("WR", PartType::ActiveWheel, 1, 0, {}, {radiusParam}),
                   part("B1", PartType::FixedBrick, 0, 0,
                        {part("B2", PartType::FixedBrick, 0, 0,
                              {part("CL", PartType::PassiveWheel, 2, 0, {}, {radiusParam}),
                               part("CR", PartType::PassiveWheel, 1, 0, {}, {radiusParam})})})});
}

// Two output neurons with constant outputs: a sigmoid of its bias (no inputs).
brain::BrainGenome constantOutputs(const body::Body& b, double biasLeft, double biasRight) {
  brain::BrainGenome g = oscillatorBrain(b, 0.0);
  for (auto& n : g.neurons) {
    if (n.layer != brain::Layer::Output) continue;
    n.type = brain::NeuronType::Sigmoid;
    n.gain = 1.0;
    n.bias = n.bodyPartId == "WL" ? biasLeft : biasRight;
  }
  return g;
}

TEST(RotationalParts, WheelIsASolidCylinderWithRobogensMassAndInertia) {
  const body::Body b = car(0.2);  // radius 0.03 + 0.2 * 0.05 = 0.04 m
  const auto m = detail::buildRobotModel(b, detail::PoseSource::Assembly);
  // Bodies: core side (core, bricks, servos, plates, axles) and one per wheel.
  ASSERT_EQ(m.bodies.size(), 5u);
  ASSERT_EQ(m.joints.size(), 4u);
  ASSERT_EQ(m.motorJoints.size(), 2u);
  const double r = 0.04, h = dims::kWheelThickness;
  for (int j : m.motorJoints) {
    const auto& joint = m.joints[static_cast<std::size_t>(j)];
    EXPECT_TRUE(joint.rotation);
    const auto& wheel = m.bodies[static_cast<std::size_t>(joint.bodyB)];
    EXPECT_DOUBLE_EQ(wheel.mass, dims::kActiveWheelMass);
    ASSERT_EQ(wheel.boxes.size(), 1u);
    EXPECT_TRUE(wheel.boxes[0].cylinder);
    // m r²/2 about the axle, m (r²/4 + h²/12) across it (principal moments in ascending order).
    const double axial = dims::kActiveWheelMass * r * r / 2,
                 across = dims::kActiveWheelMass * (r * r / 4 + h * h / 12);
    std::vector<double> moments{wheel.inertia.x(), wheel.inertia.y(), wheel.inertia.z()};
    std::sort(moments.begin(), moments.end());
    EXPECT_NEAR(moments[0], across, test::kExact);
    EXPECT_NEAR(moments[1], across, test::kExact);
    EXPECT_NEAR(moments[2], axial, test::kExact);
  }
  // The whole robot weighs what the parts table says.
  const double expected = dims::kCoreMass + 2 * dims::kBrickMass +
                          2 * body::partSpec(PartType::ActiveWheel).mass +
                          2 * body::partSpec(PartType::PassiveWheel).mass;
  EXPECT_NEAR(m.mass, expected, test::kExact);
  // Resting on its wheels: the lowest point is a wheel's rim, r below the axle (at the core's centre height).
  EXPECT_NEAR(m.minZ, -r, test::kTight);
}

TEST(RotationalParts, CylinderLyingOnTheFloorTouchesAtTheBottomOfBothRims) {
  btVector3 points[4];
  btScalar d[4];
  // Axis along y, centre 1 mm lower than its radius: both discs' lowest points, 1 mm deep.
  const int n = detail::cylinderFloorPoints(btVector3(0.1f, 0.2f, 0.039f), btVector3(0, 1, 0), 0.0015f, 0.04f,
                                            btVector3(0, 0, 1), 0, points, d);
  ASSERT_EQ(n, 2);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(d[i], -0.001f, 1e-6f);
    EXPECT_NEAR(points[i].z(), -0.001f, 1e-6f);
    EXPECT_NEAR(points[i].x(), 0.1f, 1e-6f);
    EXPECT_NEAR(std::abs(points[i].y() - 0.2f), 0.0015f, 1e-6f);
  }
  // Lifted clear: nothing. Standing on an end, 2 mm into the floor: four rim points at that depth.
  EXPECT_EQ(detail::cylinderFloorPoints(btVector3(0, 0, 0.05f), btVector3(0, 1, 0), 0.0015f, 0.04f,
                                        btVector3(0, 0, 1), 0, points, d),
            0);
  ASSERT_EQ(detail::cylinderFloorPoints(btVector3(0, 0, 0.003f), btVector3(0, 0, 1), 0.005f, 0.04f,
                                        btVector3(0, 0, 1), 0, points, d),
            4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(d[i], -0.002f, 1e-6f);
    EXPECT_NEAR(std::hypot(points[i].x(), points[i].y()), 0.04f, 1e-6f);
  }
}

// The car's driven wheels sit on opposite faces, their axles pointing opposite ways: opposite commands drive
// it straight at ω r, where a brain output y asks for ω = (2y - 1) 2π rad/s (RoboGen's RotationMotor).
class CarOnBothEngines : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(RotationalParts, CarOnBothEngines,
                         ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const auto& info) { return std::string(engineName(info.param)); });

TEST_P(CarOnBothEngines, RollsAtTheCommandedWheelSpeedTimesTheRadius) {
  const body::Body b = car(0.2);
  const robot::Robot r = robotOf(b, constantOutputs(b, 1.0, -1.0));
  SimConfig config;
  config.engine = GetParam();
  config.seconds = 4.0;
  Simulation sim(r, emptyArena(), config);
  EXPECT_EQ(sim.inputCount(), body::kImuInputs);
  const EvaluationOutcome out = runEpisode(sim, r.brain, {});
  ASSERT_TRUE(out.valid) << out.invalidReason;
  const double y = 1.0 / (1.0 + std::exp(1.0));  // the neuron's output: sigmoid(-bias)
  const double omega = std::abs(2 * y - 1) * 2 * std::numbers::pi;
  const double expected = omega * 0.04 * config.seconds;
  const double travelled = std::hypot(out.end.x - out.start.x, out.end.y - out.start.y);
  EXPECT_NEAR(travelled, expected, 0.03 * expected)
      << "travelled " << travelled << " m, rolling " << expected;
  // Straight ahead (the core's +x), give or take a few degrees.
  EXPECT_LT(std::abs(out.end.y - out.start.y), 0.1 * travelled);
}

TEST(RotationalParts, TheImulessCoreHasNoInputsAndTheRotatorDrivesAtSpeed) {
  // A rotator floating clear of the floor is loaded by nothing but its own plate's inertia, so it turns at
  // the asked-for speed.
  body::Body b = bodyWith({part("R", PartType::Rotator, 0)});
  b.root.type = PartType::CoreNoImu;
  brain::BrainGenome g = oscillatorBrain(b, 0.0);
  for (auto& n : g.neurons) {
    n.type = brain::NeuronType::Sigmoid;
    n.bias = -1.0;  // output sigmoid(1) = 0.731: ω = +2.90 rad/s
  }
  const robot::Robot r = robotOf(b, g);
  EXPECT_TRUE(body::ioLayout(b).inputs.empty());
  SimConfig config;
  config.gravity = 0;  // floating, 10 cm above the floor: nothing loads the rotator
  config.startHeight = 0.1;
  Simulation sim(r, emptyArena(), config);
  EXPECT_EQ(sim.inputCount(), 0);
  ASSERT_EQ(sim.motorCount(), 1);
  const std::vector<double> out{1.0 / (1.0 + std::exp(-1.0))};
  sim.setMotorTargets(out);
  for (int i = 0; i < 20; ++i) sim.stepControl();
  const double a0 = sim.jointAngles()[0];
  sim.stepControl();
  const double a1 = sim.jointAngles()[0];
  const double omega = (2 * out[0] - 1) * 2 * std::numbers::pi;
  const double rate =
      std::remainder(a1 - a0, 2 * std::numbers::pi) / (config.timeStep * config.stepsPerControl());
  EXPECT_NEAR(std::abs(rate), omega, 0.02 * omega);
}

robot::Robot importRobogen(const std::string& text) {
  const Json json = Json::parse(text);
  return robot::robotFromRobogenJson(JsonCursor(json, "robot.json"));
}

TEST(RotationalParts, ImportChecksTheWheelRadiusAndRefusesChildrenOfAPassiveWheel) {
  const std::string head =
      R"({"id": 1, "body": {"part": [{"id": "Core", "type": "CoreComponentNoIMU", "root": true, "orientation": 0},
          {"id": "W", "type": "PassiveWheel", "root": false, "orientation": 0, "evolvableParam": [{"paramValue": )";
  // In range: the radius comes back in metres on export.
  const robot::Robot ok = importRobogen(
      head + R"(0.05}]}], "connection": [{"src": "Core", "dest": "W", "srcSlot": 1, "destSlot": 0}]}})");
  EXPECT_EQ(ok.body.root.type, PartType::CoreNoImu);
  const Json back = robot::toRobogenJson(ok);
  EXPECT_NEAR(back["body"]["part"][1]["evolvableParam"][0]["paramValue"].get<double>(), 0.05, test::kExact);
  EXPECT_EQ(back["body"]["part"][0]["type"], "CoreComponentNoIMU");
  // Out of RoboGen's range: the field is named.
  try {
    importRobogen(head +
                  R"(0.2}]}], "connection": [{"src": "Core", "dest": "W", "srcSlot": 1, "destSlot": 0}]}})");
    ADD_FAILURE() << "a 0.2 m wheel was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("paramValue"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.03, 0.08]"), std::string::npos) << e.what();
  }
  // A child on a passive wheel: refused with the reason.
  try {
    importRobogen(head + R"(0.05}]}, {"id": "H", "type": "ActiveHinge", "root": false, "orientation": 0}],
        "connection": [{"src": "Core", "dest": "W", "srcSlot": 1, "destSlot": 0},
                       {"src": "W", "dest": "H", "srcSlot": 1, "destSlot": 0}]}})");
    ADD_FAILURE() << "a child of a passive wheel was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("PassiveWheel takes no children"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace recolab::sim
