// SPDX-License-Identifier: GPL-3.0-or-later
// Simulator behaviour against physics and the sensor models, not against its own output. Every test runs
// on both engines (SimConfig::engine): ReCoLab's and the Bullet reference must each pass it.

#include "recolab/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "sim_helpers.hpp"
#include "support/fixtures.hpp"

namespace recolab::sim {
namespace {

using body::PartType;
using namespace recolab::test;
namespace dims = body::dims;

constexpr double kG = 9.81;

double hingeDeg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

class Engines : public ::testing::TestWithParam<Engine> {
 protected:
  SimConfig config() const {
    SimConfig c;
    c.engine = GetParam();
    return c;
  }
};

INSTANTIATE_TEST_SUITE_P(Simulation, Engines, ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const ::testing::TestParamInfo<Engine>& info) {
                           return std::string(engineName(info.param));
                         });

// A lone core falls freely, then rests on the floor at half its height.
TEST_P(Engines, DroppedBrickFallsWithGravityAndRestsOnTheFloor) {
  SimConfig cfg = config();
  cfg.startHeight = 0.5;
  cfg.holdSteps = 0;  // from rest at construction (a hold step would already have fallen one step)
  Simulation sim(robotOf(body::Body{}), emptyArena(), cfg);
  const double z0 = sim.corePose().z;
  EXPECT_NEAR(z0, 0.5 + dims::kBrickHeight / 2, 1e-6);
  const int n = 40;  // 0.2 s: falls ~0.2 m, still 0.3 m above the floor
  for (int i = 0; i < n; ++i) ASSERT_TRUE(sim.stepPhysics());
  const double t = n * cfg.timeStep;
  const double analytic = z0 - 0.5 * kG * t * t;
  // A first-order integrator lags the analytic parabola by at most g·dt·t; semi-implicit Euler's exact
  // discrete solution is z0 − g·dt²·n(n+1)/2.
  EXPECT_NEAR(sim.corePose().z, analytic, kG * cfg.timeStep * t);
  EXPECT_NEAR(sim.corePose().z, z0 - kG * cfg.timeStep * cfg.timeStep * n * (n + 1) / 2.0, 1e-4);
  for (int i = 0; i < 600; ++i) ASSERT_TRUE(sim.stepPhysics()) << sim.invalidReason();
  EXPECT_NEAR(sim.corePose().z, dims::kBrickHeight / 2, test::kMillimetre);
}

TEST_P(Engines, RobotIsPlacedRestingOnTheFloorAtTheStartPose) {
  arena::Arena a = emptyArena();
  a.starts = {arena::Pose2{0.3, -0.2, 0.5}};
  SimConfig cfg = config();
  cfg.startHeight = 0.0;
  cfg.holdSteps = 0;  // the pose as placed
  Simulation sim(robotOf(body::Body{}), a, cfg);
  const CorePose p = sim.corePose();
  EXPECT_NEAR(p.x, 0.3, 1e-6);
  EXPECT_NEAR(p.y, -0.2, 1e-6);
  EXPECT_NEAR(p.z, dims::kBrickHeight / 2, 1e-6);
  EXPECT_NEAR(p.yaw, 0.5, 1e-6);
  const arena::Pose2 other{-1.0, 1.0, -1.0};
  Simulation sim2(robotOf(body::Body{}), a, cfg, &other);
  EXPECT_NEAR(sim2.corePose().x, -1.0, 1e-6);
  EXPECT_NEAR(sim2.corePose().yaw, -1.0, 1e-6);
  // By default the robot starts RoboGen's 2 mm above the floor and has fallen for the one hold step
  // (semi-implicit Euler from rest: g dt²) when the brain first acts.
  Simulation dropped(robotOf(body::Body{}), a, config());
  EXPECT_NEAR(dropped.corePose().z, dims::kBrickHeight / 2 + 0.002 - kG * 0.005 * 0.005, 1e-6);
  EXPECT_NEAR(dropped.corePose().x, 0.3, 1e-6);
  // It lands and rests at half its height.
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(dropped.stepPhysics()) << dropped.invalidReason();
  EXPECT_NEAR(dropped.corePose().z, dims::kBrickHeight / 2, 1e-4);
}

TEST_P(Engines, RobotWithoutMotorsStaysWherePlaced) {
  // Core with bricks on three sides and a passive hinge: nothing drives it.
  const body::Body b =
      bodyWith({part("B1", PartType::FixedBrick, 0), part("B2", PartType::FixedBrick, 1),
                part("B3", PartType::FixedBrick, 2, 0, {part("S", PartType::LightSensor, 0)})});
  Simulation sim(robotOf(b), emptyArena(), config());
  // Let it land from RoboGen's 2 mm start drop (0.5 s) first.
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sim.stepPhysics()) << sim.invalidReason();
  const CorePose start = sim.corePose();
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(sim.stepPhysics()) << sim.invalidReason();  // 10 s
  const CorePose end = sim.corePose();
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y, end.z - start.z), 1e-3);
  EXPECT_LT(std::abs(end.yaw - start.yaw), 1e-3);
}

TEST_P(Engines, ServoReachesConstantTargetWithinVelocityLimit) {
  // Weightless, so nothing but the servo acts on the hinge.
  SimConfig cfg = config();
  cfg.gravity = 0.0;
  cfg.startHeight = 0.1;
  const body::Body b =
      bodyWith({part("H", PartType::ActiveHinge, 0, 0, {part("B", PartType::FixedBrick, 0)})});
  Simulation sim(robotOf(b), emptyArena(), cfg);
  ASSERT_EQ(sim.motorCount(), 1);
  for (double output : {1.0, 0.0, 0.75}) {
    const double target = (output * 2 - 1) * cfg.servo.rangeDeg * std::numbers::pi / 180.0;
    const std::vector<double> out{output};
    sim.setMotorTargets(out);
    double prev = sim.jointAngles()[0];
    double fastest = 0.0;
    for (int i = 0; i < 200; ++i) {  // 1 s: 90° at 5.24 rad/s takes 0.3 s
      ASSERT_TRUE(sim.stepPhysics()) << sim.invalidReason();
      const double a = sim.jointAngles()[0];
      fastest = std::max(fastest, std::abs(a - prev) / cfg.timeStep);
      prev = a;
    }
    EXPECT_NEAR(hingeDeg(prev), hingeDeg(target), 1.0) << "output " << output;
    EXPECT_LE(fastest, cfg.servo.maxVelocity * 1.02) << "output " << output;
    EXPECT_GT(fastest, cfg.servo.maxVelocity * 0.5) << "output " << output;  // it did move at speed
  }
}

// Where a sensor on the core's +x slot reads (RoboGen's sensor models): the core's slot point, then half a
// slot plate and the 6 mm sensor displacement.
constexpr double kSensorX = dims::kBrickSlotDepth + dims::kSlotThickness / 2 + dims::kSensorDisplacement;
// RoboGen's ambient light (scenario/Environment.h DEFAULT_AMBIENT_LIGHT), which every light sensor of a
// Robogen body reads on top of the lights.
constexpr double kAmbientLight = 0.04;

// Sensor tests read the robot as placed: resting on the floor (no start drop), before any step.
SimConfig placed(SimConfig c) {
  c.startHeight = 0.0;
  c.holdSteps = 0;
  return c;
}

// Core with an IR sensor looking along +x; a wall (obstacle) whose near face is `d` in front of the sensor.
double irReading(const SimConfig& config, double d) {
  const body::Body b = bodyWith({part("IR", PartType::IrSensor, 0)});
  arena::Arena a = emptyArena();
  const double sensorX = kSensorX;
  const double thick = 0.1;
  a.obstacles.push_back({sensorX + d + thick / 2, 0.0, thick, 1.0, 0.2, 0.0});
  Simulation sim(robotOf(b), a, config);
  EXPECT_EQ(sim.inputCount(), 7);
  const double atReset = sim.sensors()[6];
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(sim.stepPhysics());
  EXPECT_NEAR(sim.sensors()[6], atReset, 2e-3);  // a robot at rest reads the same
  return sim.sensors()[6];
}

TEST_P(Engines, InfraredReadsOneMinusDistanceOverRange) {
  constexpr double kRange = 0.255;
  EXPECT_NEAR(irReading(placed(config()), 0.10), 1 - 0.10 / kRange, 2e-3);
  EXPECT_NEAR(irReading(placed(config()), 0.20), 1 - 0.20 / kRange, 2e-3);
  EXPECT_EQ(irReading(placed(config()), 0.30), 0.0);
}

// RoboGen's IR sensor keeps the last contact ODE reports, and ODE reports the arena's boxes in the order
// the arena lists them, last the first (SimConfig::irHits): with two obstacles on the ray, the far one
// listed first, RoboGen's rule reads the far one and the nearest rule the near one.
TEST_P(Engines, InfraredReadsTheFirstListedArenaBoxWithRobogensRule) {
  constexpr double kRange = 0.255;
  const body::Body b = bodyWith({part("IR", PartType::IrSensor, 0)});
  arena::Arena a = emptyArena();
  const double thick = 0.02;
  a.obstacles.push_back({kSensorX + 0.15 + thick / 2, 0.0, thick, 1.0, 0.2, 0.0});
  a.obstacles.push_back({kSensorX + 0.05 + thick / 2, 0.0, thick, 1.0, 0.2, 0.0});
  for (const IrHits hits : {IrHits::Nearest, IrHits::Robogen}) {
    SimConfig c = placed(config());
    c.irHits = hits;
    Simulation sim(robotOf(b), a, c);
    const double d = hits == IrHits::Robogen ? 0.15 : 0.05;
    EXPECT_NEAR(sim.sensors()[6], 1 - d / kRange, 2e-3) << irHitsName(hits);
  }
}

// Core with a light sensor along +x; one light straight ahead at distance d (same height), optionally with
// an obstacle half way.
double lightReading(const SimConfig& config, double d, bool blocked) {
  const body::Body b = bodyWith({part("L", PartType::LightSensor, 0)});
  arena::Arena a = emptyArena();
  const double sensorX = kSensorX;
  const double z = dims::kBrickHeight / 2;
  a.lights.push_back({sensorX + d, 0.0, z, 1.0});
  if (blocked) a.obstacles.push_back({sensorX + d / 2, 0.0, 0.05, 0.5, 0.3, 0.0});
  Simulation sim(robotOf(b), a, placed(config));
  return sim.sensors()[6];
}

TEST_P(Engines, LightFallsWithDistanceAndIsZeroBehindAnObstacle) {
  // Light on the sensor axis: angular factor 1/(1+exp(-4.806)), distance factor min(1, 0.15634/d²), plus
  // the ambient light, clamped to 1.
  const double angular0 = 1.0 / (1.0 + std::exp(-4.80599073));
  const double near = lightReading(config(), 0.5, false), far = lightReading(config(), 1.0, false);
  EXPECT_NEAR(near, kAmbientLight + angular0 * 0.15634027 / 0.25, 1e-3);
  EXPECT_NEAR(far, kAmbientLight + angular0 * 0.15634027 / 1.0, 1e-3);
  EXPECT_GT(near, far);
  // Closer than 0.395 m the distance factor saturates: 0.04 + 0.992 > 1 is clamped.
  EXPECT_NEAR(lightReading(config(), 0.2, false), 1.0, test::kTight);
  EXPECT_NEAR(lightReading(config(), 0.5, true), kAmbientLight,
              test::kTight);  // blocked: only the ambient light
}

TEST_P(Engines, LightOffAxisIsAttenuatedAndZeroBeyondTheCutoff) {
  const body::Body b = bodyWith({part("L", PartType::LightSensor, 0)});
  const double sensorX = kSensorX;
  const double z = dims::kBrickHeight / 2;
  auto reading = [&](double deg) {
    arena::Arena a = emptyArena();
    const double r = 0.3, rad = deg * std::numbers::pi / 180.0;
    a.lights.push_back({sensorX + r * std::cos(rad), r * std::sin(rad), z, 1.0});
    Simulation sim(robotOf(b), a, placed(config()));
    return sim.sensors()[6];
  };
  EXPECT_NEAR(reading(20.0), kAmbientLight + 1.0 / (1.0 + std::exp(0.26530016 * 20.0 - 4.80599073)), 2e-3);
  EXPECT_NEAR(reading(60.0), kAmbientLight,
              test::kTight);  // beyond the 42 degree cutoff: only the ambient light
}

TEST_P(Engines, ImuAtRestReadsGravityUpAndNoRotation) {
  Simulation sim(robotOf(body::Body{}), emptyArena(), config());
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(sim.stepPhysics());
  const auto s = sim.sensors();
  EXPECT_NEAR(s[0], 0.0, 0.05);
  EXPECT_NEAR(s[1], 0.0, 0.05);
  EXPECT_NEAR(s[2], kG, 0.05);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(s[static_cast<std::size_t>(i)], 0.0, 0.01);
}

TEST_P(Engines, ImuInFreeFallReadsZeroSpecificForce) {
  SimConfig cfg = config();
  cfg.startHeight = 1.0;
  Simulation sim(robotOf(body::Body{}), emptyArena(), cfg);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(sim.stepPhysics());
  EXPECT_NEAR(sim.sensors()[2], 0.0, 1e-3);
}

// Core with two legs: a hinge on the +x and -x faces, each carrying a brick (hinge axes horizontal).
body::Body twoLegs() {
  return bodyWith({part("H1", PartType::ActiveHinge, 0, 0, {part("F1", PartType::FixedBrick, 0)}),
                   part("H2", PartType::ActiveHinge, 2, 0, {part("F2", PartType::FixedBrick, 0)})});
}

double travelled(const EvaluationOutcome& o) {
  return std::hypot(o.end.x - o.start.x, o.end.y - o.start.y);
}

TEST_P(Engines, OscillatingRobotMovesAndMotionlessOneDoesNot) {
  const body::Body b = twoLegs();
  {
    const robot::Robot r = robotOf(b, oscillatorBrain(b, 1.0, 1.0, 0.25));
    Simulation sim(r, emptyArena(), config());
    const EvaluationOutcome o = runEpisode(sim, r.brain, EvaluateOptions{});
    ASSERT_TRUE(o.valid) << o.invalidReason;
    EXPECT_NEAR(o.seconds, 8.0, test::kTight);
    EXPECT_GT(travelled(o), 0.05);
  }
  {
    const robot::Robot r = robotOf(b, oscillatorBrain(b, 0.0));
    Simulation sim(r, emptyArena(), config());
    const EvaluationOutcome o = runEpisode(sim, r.brain, EvaluateOptions{});
    ASSERT_TRUE(o.valid) << o.invalidReason;
    EXPECT_LT(travelled(o), 0.005);
  }
}

bool sameSamples(const Recording& a, const Recording& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample& x = a.samples[i];
    const Sample& y = b.samples[i];
    if (x.t != y.t || x.core.x != y.core.x || x.core.y != y.core.y || x.core.z != y.core.z ||
        x.core.yaw != y.core.yaw || x.inputs != y.inputs || x.outputs != y.outputs)
      return false;
  }
  return true;
}

TEST_P(Engines, SameEvaluationIsBitIdenticalAfterResetAndAcrossThreads) {
  const body::Body b =
      bodyWith({part("H1", PartType::ActiveHinge, 0, 0, {part("IR", PartType::IrSensor, 0)}),
                part("H2", PartType::ActiveHinge, 2, 0, {part("F2", PartType::FixedBrick, 0)}),
                part("L", PartType::LightSensor, 1)});
  const robot::Robot r = robotOf(b, oscillatorBrain(b, 0.9, 0.8, 0.3));
  arena::Arena a;  // walls on
  a.lights.push_back({0.5, 0.5, 0.1, 1.0});
  a.obstacles.push_back({0.3, 0.0, 0.1, 0.5, 0.2, 0.3});
  SimConfig cfg = config();
  cfg.noise.sensorSigma = 0.01;
  cfg.noise.motorFraction = 0.05;
  EvaluateOptions opt;
  opt.seconds = 3.0;
  opt.recordSamples = true;
  opt.seed = 42;
  auto evaluate = [&] {
    Simulation sim(r, a, cfg);
    return runEpisode(sim, r.brain, opt).recording;
  };
  const Recording fresh = evaluate();
  ASSERT_EQ(fresh.samples.size(), 75u);

  Simulation sim(r, a, cfg);
  const Recording first = runEpisode(sim, r.brain, opt).recording;
  EvaluateOptions other = opt;
  other.seed = 7;
  const Recording different = runEpisode(sim, r.brain, other).recording;  // dirty the state in between
  const Recording again = runEpisode(sim, r.brain, opt).recording;
  EXPECT_TRUE(sameSamples(fresh, first));
  EXPECT_TRUE(sameSamples(fresh, again));
  EXPECT_FALSE(sameSamples(fresh, different));  // the seed matters (noise is on)

  Recording t1, t2;
  std::thread a1([&] { t1 = evaluate(); });
  std::thread a2([&] { t2 = evaluate(); });
  a1.join();
  a2.join();
  EXPECT_TRUE(sameSamples(fresh, t1));
  EXPECT_TRUE(sameSamples(fresh, t2));
}

TEST_P(Engines, ImpossibleRobotThrowsAClearError) {
  const double nan = std::nan("");
  const body::Body b = bodyWith({part("Bar", PartType::ParametricJoint, 0, 0, {}, {nan, 0.5})});
  try {
    Simulation sim(robotOf(b), emptyArena(), config());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Bar"), std::string::npos) << e.what();
  }
  body::Body twoInOneSlot =
      bodyWith({part("A", PartType::FixedBrick, 0), part("B", PartType::FixedBrick, 0)});
  EXPECT_THROW(Simulation(robotOf(twoInOneSlot), emptyArena(), config()), Error);
}

TEST_P(Engines, AbsurdServoEndsInvalidWithAReason) {
  const body::Body b = twoLegs();
  const robot::Robot r = robotOf(b, oscillatorBrain(b, 1.0, 0.2));
  SimConfig cfg = config();
  cfg.servo.maxTorque = 1e7;
  cfg.servo.maxVelocity = 1e7;
  cfg.servo.proportionalGain = 1e4;
  Simulation sim(r, emptyArena(), cfg);
  const EvaluationOutcome o = runEpisode(sim, r.brain, EvaluateOptions{});
  EXPECT_FALSE(o.valid);
  EXPECT_FALSE(o.invalidReason.empty());
  EXPECT_LT(o.seconds, 8.0);
  EXPECT_FALSE(sim.stepPhysics());  // stays stopped
  sim.reset(1);                     // and a reset makes it usable again
  EXPECT_TRUE(sim.valid());
}

TEST_P(Engines, NonFinitePhysicsEndsInvalidNamingTheCause) {
  SimConfig cfg = config();
  cfg.gravity = std::nan("");
  Simulation sim(robotOf(body::Body{}), emptyArena(), cfg);
  EXPECT_FALSE(sim.stepControl());
  EXPECT_FALSE(sim.valid());
  EXPECT_NE(sim.invalidReason().find("not finite"), std::string::npos) << sim.invalidReason();
}

TEST_P(Engines, LinkPosesCoverEveryLinkAndStartAtTheAssembly) {
  const body::Body b = twoLegs();
  Simulation sim(robotOf(b), emptyArena(), placed(config()));
  std::vector<LinkPose> poses;
  sim.linkPoses(poses);
  ASSERT_EQ(poses.size(), 7u);  // core 1, two hinges 2 each, two bricks 1 each
  // The core link is the core frame: at the origin, half a brick up, unrotated.
  EXPECT_NEAR(poses[0].pz, dims::kBrickHeight / 2, 1e-5);
  EXPECT_NEAR(std::abs(poses[0].qw), 1.0, 1e-5);
  // The first brick (index 3: core, H1 link 0, H1 link 1, F1) hangs from the +x hinge's child slot: the
  // core's slot point (19 mm) plus the hinge's 38.5 mm.
  EXPECT_NEAR(poses[3].px, dims::kBrickSlotDepth + 0.0385, 1e-5);
}

}  // namespace
}  // namespace recolab::sim
