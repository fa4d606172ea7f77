// SPDX-License-Identifier: GPL-3.0-or-later
// Rewards (Eqs. 5.23–5.25) against hand-computed geometry, the IR sensor directions against the core's
// face layout, the sensor reward's selection rule and fallbacks, and the registry.

#include "recolab/learning/reward.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "recolab/common/error.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/robot/robot.hpp"
#include "support/fixtures.hpp"

namespace recolab::learning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Reward, WrapAngleMapsIntoHalfOpenPiInterval) {
  EXPECT_NEAR(wrapAngle(3 * std::numbers::pi), std::numbers::pi, test::kTight);
  EXPECT_NEAR(wrapAngle(-std::numbers::pi), std::numbers::pi, test::kTight);
  EXPECT_NEAR(wrapAngle(350 * kDeg), -10 * kDeg, test::kTight);
  EXPECT_NEAR(wrapAngle(-370 * kDeg), -10 * kDeg, test::kTight);
  EXPECT_NEAR(wrapAngle(0.3), 0.3, test::kExact);
}

TEST(Reward, SteeringRewardThresholdsOfEquation5_24) {
  EXPECT_EQ(steeringReward(0.0), 0.0);
  EXPECT_EQ(steeringReward(9.9 * kDeg), 0.0);
  EXPECT_EQ(steeringReward(-9.9 * kDeg), 0.0);
  EXPECT_EQ(steeringReward(10.0 * kDeg + 1e-12), -1.0);
  EXPECT_EQ(steeringReward(-30 * kDeg), -1.0);
  EXPECT_EQ(steeringReward(45.0 * kDeg - 1e-12), -1.0);
  EXPECT_EQ(steeringReward(45.1 * kDeg), -10.0);
  EXPECT_EQ(steeringReward(180 * kDeg), -10.0);
  EXPECT_EQ(steeringReward(355 * kDeg), 0.0);  // = −5°
}

body::BodyNode ir(const std::string& id, int slot) {
  return {id, body::PartType::IrSensor, 0, slot, {}, {}};
}

TEST(Reward, IrSensorDirectionsFollowTheCoreFaces) {
  // Core child slots 0..3 face +x, +y, −x, −y; an IR sensor looks straight out of the face it sits on.
  body::Body b;
  for (int slot = 0; slot < 4; ++slot) b.root.children.push_back(ir("S" + std::to_string(slot), slot));
  const auto dirs = irSensorDirections(b);
  ASSERT_EQ(dirs.size(), 4u);
  const double expected[] = {0.0, 90.0, 180.0, -90.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(dirs[static_cast<std::size_t>(i)].partId, "S" + std::to_string(i));
    EXPECT_NEAR(std::abs(wrapAngle(dirs[static_cast<std::size_t>(i)].azimuth - expected[i] * kDeg)), 0.0,
                1e-9)
        << i;
    EXPECT_NEAR(dirs[static_cast<std::size_t>(i)].elevation, 0.0, test::kTight);
  }
  // Down a chain: core +y face → active hinge → sensor still looks along +y; orientation (a roll about the
  // look axis) does not change where it looks.
  body::Body chain;
  body::BodyNode hinge{"H", body::PartType::ActiveHinge, 0, 1, {}, {}};
  body::BodyNode sensor = ir("S", 0);
  sensor.orientation = 1;
  hinge.children.push_back(sensor);
  chain.root.children.push_back(hinge);
  const auto c = irSensorDirections(chain);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].azimuth, 90 * kDeg, test::kTight);
  EXPECT_NEAR(c[0].elevation, 0.0, test::kTight);
  EXPECT_TRUE(irSensorDirections(body::Body{}).empty());
}

// A lone core (it stays where it is put) at `start`.
struct Scene {
  robot::Robot robot;
  arena::Arena arena;
  std::unique_ptr<sim::Simulation> sim;
  Scene(const body::Body& body, arena::Pose2 start) {
    robot.body = body;
    Rng rng(1);
    robot.brain = brain::randomBrain(brain::BrainKind::FeedForward, body, rng, {});
    sim = std::make_unique<sim::Simulation>(robot, arena, sim::SimConfig{}, &start);
  }
};

RewardContext contextFor(const body::Body& body, double gx, double gy) {
  RewardContext c;
  c.goal = {"G", gx, gy, 0.1};
  c.irSensors = irSensorDirections(body);
  c.bodyKnown = true;
  return c;
}

TEST(Reward, EuclidIsMinusTheDistanceToTheGoal) {
  Scene s(body::Body{}, {0.5, -0.5, 0.0});
  auto r = makeReward("euclid", contextFor(s.robot.body, 0.5 + 0.3, -0.5 + 0.4));
  r->begin(*s.sim);
  EXPECT_NEAR(r->reward(*s.sim, {}), -0.5, 1e-4);  // 3-4-5 triangle, core resting at its start
  EXPECT_EQ(r->name(), "euclid");
}

TEST(Reward, SteerJudgesTheTurnFromTheCoreHeadingToTheGoal) {
  struct Case {
    double yawDeg, gx, gy, expected;
  };
  // From (0,0): bearings atan2(gy, gx) minus the heading.
  const Case cases[] = {
      {0, 1.0, 0.05, 0.0},      // 2.9°
      {0, 1.0, -0.17, 0.0},     // −9.6°
      {0, 1.0, 0.5, -1.0},      // 26.6°
      {0, 1.0, -0.9, -1.0},     // −42°
      {0, 0.0, 1.0, -10.0},     // 90°
      {0, -1.0, 0.0, -10.0},    // 180°
      {90, 0.05, 1.0, 0.0},     // facing +y, goal at 87.1°
      {-135, -1.0, -1.1, 0.0},  // facing −135°, goal at −132.3°
      {170, 1.0, 0.0, -10.0},   // facing back: needs 170°
  };
  for (const Case& k : cases) {
    Scene s(body::Body{}, {0.0, 0.0, k.yawDeg * kDeg});
    auto r = makeReward("steer", contextFor(s.robot.body, k.gx, k.gy));
    r->begin(*s.sim);
    EXPECT_EQ(r->reward(*s.sim, {}), k.expected) << "yaw " << k.yawDeg << " goal " << k.gx << "," << k.gy;
  }
}

TEST(Reward, SensorPicksTheIrSensorClosestToTheDirectionOfMotion) {
  body::Body twoSensors;  // front (+x) and left (+y)
  twoSensors.root.children = {ir("F", 0), ir("L", 1)};
  // Standing still: motion = heading (+x): the front sensor is aligned.
  Scene here(twoSensors, {0.0, 0.0, 0.0});
  auto r = makeReward("sensor", contextFor(twoSensors, 1.0, 1.0));
  EXPECT_EQ(r->name(), "sensor");
  r->begin(*here.sim);
  EXPECT_EQ(r->reward(*here.sim, {}), 0.0);
  // Moving to +y (seen as the displacement between two control steps): the left sensor is aligned.
  Scene north(twoSensors, {0.0, 0.1, 0.0});
  r->begin(*here.sim);
  EXPECT_EQ(r->reward(*north.sim, {}), 0.0);
  // Moving diagonally: both sensors are 45° off.
  Scene diagonal(twoSensors, {0.1, 0.1, 0.0});
  r->begin(*here.sim);
  EXPECT_EQ(r->reward(*diagonal.sim, {}), -1.0);
  // Moving backwards (−x): 90° from either sensor (the left one is frontal, |90°| ≤ 90°).
  Scene back(twoSensors, {-0.1, 0.0, 0.0});
  r->begin(*here.sim);
  EXPECT_EQ(r->reward(*back.sim, {}), -10.0);
}

TEST(Reward, SensorPrefersFrontalSensors) {
  body::Body b;  // left (+y, frontal at exactly 90°) and rear (−x)
  b.root.children = {ir("L", 1), ir("R", 2)};
  Scene here(b, {0.0, 0.0, 0.0});
  Scene back(b, {-0.1, 0.0, 0.0});
  auto r = makeReward("sensor", contextFor(b, 1.0, 1.0));
  r->begin(*here.sim);
  // Moving backwards the rear sensor would be aligned, but a frontal sensor exists: η = 90° to the left one.
  EXPECT_EQ(r->reward(*back.sim, {}), -10.0);
  // With only a rear sensor, it is used: moving backwards is then aligned.
  body::Body rear;
  rear.root.children = {ir("R", 2)};
  Scene rearHere(rear, {0.0, 0.0, 0.0});
  Scene rearBack(rear, {-0.1, 0.0, 0.0});
  auto rr = makeReward("sensor", contextFor(rear, 1.0, 1.0));
  rr->begin(*rearHere.sim);
  EXPECT_EQ(rr->reward(*rearBack.sim, {}), 0.0);
}

TEST(Reward, SensorFallsBackToSteerWithoutIrSensorsAndSaysSo) {
  auto none = makeReward("sensor", contextFor(body::Body{}, 1.0, 0.0));
  EXPECT_EQ(none->name(), "steer");
  EXPECT_NE(none->note().find("no IR sensor"), std::string::npos) << none->note();
  RewardContext unknown;
  unknown.goal = {"G", 1.0, 0.0, 0.1};
  auto blind = makeReward("sensor", unknown);
  EXPECT_EQ(blind->name(), "steer");
  EXPECT_NE(blind->note().find("body"), std::string::npos) << blind->note();
  // The fallback really computes Eq. 5.24.
  Scene s(body::Body{}, {0.0, 0.0, 0.0});
  none->begin(*s.sim);
  EXPECT_EQ(none->reward(*s.sim, {}), 0.0);
}

TEST(Learn, SensorRewardWithoutBodyFallsBackAndReportsIt) {
  robot::Robot r;
  r.body.root.children = {{"P1", body::PartType::ActiveHinge, 0, 0, {}, {}}, ir("S", 1)};
  Rng rng(2);
  r.brain = brain::randomBrain(brain::BrainKind::FeedForward, r.body, rng, {});
  arena::Arena arena;
  sim::Simulation sim(r, arena, {});
  LearningConfig c;
  c.enabled = true;
  c.episodes = 1;
  c.episodeSeconds = 0.2;
  c.reward = "sensor";
  const LearningResult withBody = learn(sim, r, {"G", 1, 1, 0.1}, c, 1);
  EXPECT_EQ(withBody.rewardUsed, "sensor");
  EXPECT_TRUE(withBody.rewardNote.empty());
  const LearningResult brainOnly = learn(sim, r.brain, {"G", 1, 1, 0.1}, c, 1);
  EXPECT_EQ(brainOnly.rewardUsed, "steer");
  EXPECT_FALSE(brainOnly.rewardNote.empty());
}

TEST(RewardRegistry, ListsBuiltinsRejectsUnknownAndAcceptsNewRewards) {
  const auto names = rewardNames();
  for (const char* n : {"euclid", "steer", "sensor"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  try {
    makeReward("nope", RewardContext{});
    ADD_FAILURE() << "unknown reward accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown reward 'nope' (known: "), std::string::npos) << e.what();
  }
  struct Constant final : Reward {
    double reward(const sim::Simulation&, std::span<const double>) override { return 2.5; }
    std::string name() const override { return "test-constant"; }
  };
  registerReward(
      {"test-constant", "always 2.5", [](const RewardContext&) { return std::make_unique<Constant>(); }});
  ASSERT_TRUE(findReward("test-constant").has_value());
  Scene s(body::Body{}, {});
  EXPECT_EQ(makeReward("test-constant", RewardContext{})->reward(*s.sim, {}), 2.5);
}

}  // namespace
}  // namespace recolab::learning
