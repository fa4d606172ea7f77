// SPDX-License-Identifier: GPL-3.0-or-later
// Simulation: the per-episode state over a shared, immutable Model (model_impl.hpp: the robot model, the
// arena's boxes, the start frame, derived constants): sensors, servos and divergence checks over one of two
// engines (SimConfig::engine), driven through one interface (engine.hpp): ReCoLab's RobotEngine
// (robot_engine.hpp, the default) or the Bullet world (bullet_engine.hpp), one per Simulation. Layout of one
// step (stepPhysics): servo commands -> the engine's step -> divergence check; the sensors are computed when
// next read. IR and light rays are exact slab tests against the arena's and the robot's boxes (raycast.hpp),
// whichever engine runs. No Bullet type leaves core/src/sim.

#include "recolab/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "bullet_math.hpp"
#include "engine.hpp"
#include "model_impl.hpp"
#include "raycast.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"
#include "robot_model.hpp"

namespace recolab::sim {

namespace {

using detail::bt;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Sensor models (SPEC §9, RoboGen's src/model/sensors).
constexpr double kIrRange = 0.255;  // m
// RoboGen's DEFAULT_AMBIENT_LIGHT (scenario/Environment.h).
constexpr double kRobogenAmbientLight = 0.04;
constexpr double kLightSlope = 0.26530016;  // 1/deg, angular factor 1/(1+exp(slope·deg − offset))
constexpr double kLightOffset = 4.80599073;
constexpr double kLightDistanceScale = 0.15634027;  // m², distance factor min(1, scale/d²)
// RoboGen declares a 15° half-aperture but its update() accepts any light within 42° of the sensor axis and
// lets the angular factor (0.0023 at 42°) do the rest; we follow the code, not the constant.
constexpr double kLightCutoffDeg = 42.0;

Isometry3d eigen(const btTransform& t) {
  Isometry3d out = Isometry3d::Identity();
  const btMatrix3x3& r = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = r[i][j];
    out.translation()[i] = t.getOrigin()[i];
  }
  return out;
}

bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace

struct Simulation::Impl {
  // The robot, its arena and the derived constants, shared with every other Simulation of the model.
  // `owner` keeps the model alive; `m` is its contents. The engine keeps references into the model.
  std::shared_ptr<const Model> owner;
  const Model::Impl& m;

  detail::Engine engine;  // SimConfig::engine's

  // Per-episode state.
  Rng rng{1};
  std::vector<double> targets;  // rad, per motor
  std::vector<double> sensors;  // IoLayout order, valid when !sensorsStale
  bool sensorsStale = false;    // a step has run since `sensors` was computed
  // Velocity of the core's IMU point at the end of the last step and of the one before (the accelerometer
  // differentiates them); kept every step, so the sensors themselves are computed only when read.
  btVector3 coreVelocity{0, 0, 0}, prevCoreVelocity{0, 0, 0};
  // RoboGen's IMU (Robogen bodies, Model::Impl::robogenSensors) differentiates the core's position twice and
  // its attitude once, step by step (src/model/sensors/ImuSensor.cpp), starting at the first step.
  bool imuStarted = false;
  btVector3 imuPosition{0, 0, 0}, imuSpeed{0, 0, 0}, imuAcceleration{0, 0, 0}, imuTurnRate{0, 0, 0};
  btQuaternion imuAttitude = btQuaternion::getIdentity();
  std::uint64_t episodeSteps = 0;
  std::uint64_t totalSteps = 0;
  bool valid = true;
  std::string invalidReason;
  // Ray-cast geometry: the robot bodies' poses of the current step.
  std::vector<Isometry3d> bodyPoses;

  explicit Impl(std::shared_ptr<const Model> model, const Model::Impl& contents)
      : owner(std::move(model)), m(contents) {}

  void fail(const std::string& what) {
    valid = false;
    std::ostringstream s;
    s << "t=" << static_cast<double>(episodeSteps) * m.dt << " s (step " << episodeSteps << "): " << what;
    invalidReason = s.str();
  }

  // The state of robot body i and hinge j.
  std::size_t bodyCount() const { return static_cast<std::size_t>(engine.bodyCount()); }
  const btTransform& bodyPose(std::size_t i) const { return engine.pose(static_cast<int>(i)); }
  const btVector3& bodyVelocity(std::size_t i) const { return engine.linearVelocity(static_cast<int>(i)); }
  const btVector3& bodyAngularVelocity(std::size_t i) const {
    return engine.angularVelocity(static_cast<int>(i));
  }
  double hingeAngle(std::size_t j) const { return engine.hingeAngle(static_cast<int>(j)); }
  void hingePivots(std::size_t j, btVector3& a, btVector3& b) const {
    engine.hingePivots(static_cast<int>(j), a, b);
  }

  // World pose of a frame attached to a robot body.
  btTransform framePose(const detail::ModelFrame& f, const btTransform& inBody) const {
    return bodyPose(static_cast<std::size_t>(f.body)) * inBody;
  }

  // IR: distance to the arena (floor, walls, obstacles) along the sensor's +x; for Robogen bodies the
  // robot's other parts too (RoboGen's ray collides with every geom but the sensor's own), else the robot is
  // transparent. Of several hits, the nearest, or RoboGen's choice (SimConfig::irHits). Needs bodyPoses up
  // to date.
  double readIr(const Isometry3d& frame, int sensorPart) const {
    const Vector3d o = frame.translation();
    const Vector3d d = frame.linear().col(0);
    const double hit =
        m.config.irHits == IrHits::Robogen ? robogenIrHit(o, d, sensorPart) : nearestIrHit(o, d, sensorPart);
    return hit <= kIrRange ? 1.0 - hit / kIrRange : 0.0;
  }

  double nearestIrHit(const Vector3d& o, const Vector3d& d, int sensorPart) const {
    double best = detail::rayFloor(o, d, kIrRange);
    for (const auto& b : m.staticBoxes) best = std::min(best, detail::rayBox(o, d, kIrRange, b));
    if (m.robogenSensors) best = std::min(best, robotHit(o, d, kIrRange, sensorPart));
    return best;
  }

  // RoboGen's sensor keeps the last contact ODE reports for its ray. ODE's space lists the geoms that moved
  // in the last step first, so after the robot's come the arena's, which never move, and the floor, created
  // before the obstacles, is reported last of all: the floor when the ray reaches it, else the first arena
  // box it meets in the arena's order, else one of the robot's boxes (RoboGen's is that of the body ODE
  // stepped first; the nearest here). Boxes are met as ODE's dCollideRayBox meets them.
  double robogenIrHit(const Vector3d& o, const Vector3d& d, int sensorPart) const {
    const double floor = detail::rayFloor(o, d, kIrRange);
    if (floor <= kIrRange) return floor;
    for (const auto& b : m.staticBoxes) {
      const double hit = detail::rayBoxOde(o, d, kIrRange, b);
      if (hit <= kIrRange) return hit;
    }
    return m.robogenSensors ? robotHit<detail::rayBoxOde>(o, d, kIrRange, sensorPart) : detail::kNoHit;
  }

  // Distance along the ray from `o` (unit `d`) to the nearest box of the robot not of part `skipPart`, within
  // `range` (> range: none), each box met as `meet` meets it. Needs bodyPoses up to date.
  template <double (*meet)(const Vector3d&, const Vector3d&, double, const detail::RayBox&) = detail::rayBox>
  double robotHit(const Vector3d& o, const Vector3d& d, double range, int skipPart) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < bodyPoses.size(); ++i) {
      const Isometry3d& t = bodyPoses[i];
      for (const auto& mb : m.robot.bodies[i].boxes) {
        if (mb.part == skipPart) continue;
        const detail::RayBox box{t * mb.pose.translation(), t.linear() * mb.pose.linear(), mb.halfExtents};
        best = std::min(best, meet(o, d, range, box));
      }
    }
    return best;
  }

  // True if anything but the sensor part itself lies on the segment from `o` along unit `d` for `dist`.
  bool occluded(const Vector3d& o, const Vector3d& d, double dist, int sensorPart) const {
    if (detail::rayFloor(o, d, dist) < dist) return true;
    for (const auto& b : m.staticBoxes) {
      if (detail::rayBox(o, d, dist, b) < dist) return true;
    }
    return robotHit(o, d, dist, sensorPart) < dist;
  }

  // Light: RoboGen's model, summed over the arena's lights and clamped to [0, 1].
  double readLight(const Isometry3d& frame, int sensorPart) const {
    double total = m.robogenSensors ? kRobogenAmbientLight : 0.0;
    const Vector3d o = frame.translation();
    const Vector3d axis = frame.linear().col(0);
    for (const auto& light : m.arena.lights) {
      Vector3d d = Vector3d(light.x, light.y, light.z) - o;
      const double dist = d.norm();
      if (!(dist > 0.0)) continue;
      d /= dist;
      const double deg = std::acos(std::clamp(axis.dot(d), -1.0, 1.0)) * kRadToDeg;
      if (deg >= kLightCutoffDeg || occluded(o, d, dist, sensorPart)) continue;
      const double angular = 1.0 / (1.0 + std::exp(kLightSlope * deg - kLightOffset));
      const double distance = std::min(1.0, kLightDistanceScale / (dist * dist));
      total += light.intensity * angular * distance;
    }
    return std::clamp(total, 0.0, 1.0);
  }

  btVector3 imuVelocity() const {
    const auto coreBody = static_cast<std::size_t>(m.robot.core.body);
    const btVector3 rel = bodyPose(coreBody).getBasis() * m.coreInBody.getOrigin();
    return bodyVelocity(coreBody) + bodyAngularVelocity(coreBody).cross(rel);
  }

  // RoboGen's IMU, once per physics step: finite differences of the core's position (velocity, then
  // acceleration) and of its attitude (turn rate in the core's previous frame), from the first step on.
  void trackImu() {
    const btTransform core = framePose(m.robot.core, m.coreInBody);
    const btVector3 p = core.getOrigin();
    const btQuaternion q = core.getRotation();
    const auto step = static_cast<btScalar>(m.dt);
    if (!imuStarted) {
      imuStarted = true;
      imuPosition = p;
      imuAttitude = q;
      imuSpeed.setZero();
      imuAcceleration.setZero();
      imuTurnRate.setZero();
      return;
    }
    const btVector3 v = (p - imuPosition) / step;
    imuAcceleration = (v - imuSpeed) / step;
    imuSpeed = v;
    imuPosition = p;
    btQuaternion turn = imuAttitude.inverse() * q;
    imuAttitude = q;
    if (m.config.acosTurnRate) {         // physics revision 4 and earlier (SimConfig::acosTurnRate)
      btScalar angle = turn.getAngle();  // [0, 2 pi]
      if (angle > SIMD_PI) angle -= SIMD_2_PI;
      imuTurnRate = turn.getAxis() * (angle / step);
      return;
    }
    // The rotation vector of the turn, from atan2 (the angle from acos of w is 7e-4 rad for w one float
    // step below 1, which made a resting robot read 0.14 rad/s; RoboGen's osg quaternions are double).
    if (turn.w() < 0) turn = -turn;  // the shorter way round
    const btVector3 axis(turn.x(), turn.y(), turn.z());
    const btScalar n = axis.length();
    imuTurnRate = n > 0 ? axis * (btScalar(2) * btAtan2(n, turn.w()) / (n * step)) : btVector3(0, 0, 0);
  }

  // Reads every sensor into `sensors`. `measure` is false at reset (the robot is at rest by definition).
  void updateSensors(bool measure) {
    sensorsStale = false;
    const auto coreBody = static_cast<std::size_t>(m.robot.core.body);
    const btTransform& corePose = bodyPose(coreBody);
    const btTransform coreWorld = corePose * m.coreInBody;
    const btVector3 accel = m.robogenSensors ? imuAcceleration
                            : measure        ? (coreVelocity - prevCoreVelocity) / static_cast<btScalar>(m.dt)
                                             : btVector3(0, 0, 0);
    // Specific force: what an accelerometer feels (acceleration minus gravity), in the core's frame.
    const btVector3 f =
        coreWorld.getBasis().transpose() * (accel + btVector3(0, 0, static_cast<btScalar>(m.config.gravity)));
    // Turn rate in the core's frame (RoboGen's is already in the core's frame of the step before).
    const btVector3 w =
        m.robogenSensors ? imuTurnRate : coreWorld.getBasis().transpose() * bodyAngularVelocity(coreBody);
    if (m.imuInputs) {
      sensors[0] = f.x();
      sensors[1] = f.y();
      sensors[2] = f.z();
      sensors[3] = w.x();
      sensors[4] = w.y();
      sensors[5] = w.z();
    }
    if (!m.robot.sensors.empty()) {
      for (std::size_t i = 0; i < bodyPoses.size(); ++i) bodyPoses[i] = eigen(bodyPose(i));
    }
    for (std::size_t i = 0; i < m.robot.sensors.size(); ++i) {
      const auto& s = m.robot.sensors[i];
      const Isometry3d frame = bodyPoses[static_cast<std::size_t>(s.frame.body)] * s.frame.inBody;
      sensors[m.imuInputs + i] =
          s.type == body::PartType::IrSensor ? readIr(frame, s.part) : readLight(frame, s.part);
    }
    if (m.config.noise.sensorSigma > 0) {
      for (double& x : sensors) x += rng.normal(0.0, m.config.noise.sensorSigma);
    }
  }

  void checkDivergence() {
    const double maxV2 = m.config.maxLinearVelocity * m.config.maxLinearVelocity;
    const double maxW2 = m.config.maxAngularVelocity * m.config.maxAngularVelocity;
    for (std::size_t i = 0; i < bodyCount(); ++i) {
      const btVector3& p = bodyPose(i).getOrigin();
      const btVector3& v = bodyVelocity(i);
      const btVector3& w = bodyAngularVelocity(i);
      const std::string& label = m.robot.bodies[i].label;
      if (!finite(p) || !finite(v) || !finite(w)) {
        fail("part '" + label + "': position or velocity is not finite");
        return;
      }
      if (v.length2() > maxV2) {
        fail("part '" + label + "': linear velocity " + std::to_string(v.length()) + " m/s exceeds " +
             std::to_string(m.config.maxLinearVelocity) + " m/s");
        return;
      }
      if (w.length2() > maxW2) {
        fail("part '" + label + "': angular velocity " + std::to_string(w.length()) + " rad/s exceeds " +
             std::to_string(m.config.maxAngularVelocity) + " rad/s");
        return;
      }
    }
    const double maxSep2 = m.config.maxSeparation * m.config.maxSeparation;
    for (std::size_t j = 0; j < m.robot.joints.size(); ++j) {
      btVector3 a, b;
      hingePivots(j, a, b);
      const double sep2 = (a - b).length2();
      if (!(sep2 <= maxSep2)) {
        fail("hinge '" + m.robot.joints[j].partId + "': its two sides separated by " +
             std::to_string(std::sqrt(sep2)) + " m (limit " + std::to_string(m.config.maxSeparation) + " m)");
        return;
      }
    }
  }
};

Simulation::Simulation(std::shared_ptr<const Model> model) {
  if (!model) throw Error("simulation: no model");
  const Model::Impl& m = *model->impl_;
  impl_ = std::make_unique<Impl>(std::move(model), m);
  Impl& s = *impl_;
  s.targets.assign(m.robot.motorJoints.size(), 0.0);
  s.sensors.assign(m.inputCount(), 0.0);
  s.bodyPoses.assign(m.robot.bodies.size(), Isometry3d::Identity());
  if (m.config.engine == Engine::Recolab) {
    s.engine = detail::Engine(
        std::make_unique<detail::RobotEngine>(m.robot, m.staticBoxes, bt(m.startFrame), m.robotEngine));
  } else {
    s.engine = detail::Engine(
        std::make_unique<detail::BulletEngine>(m.robot, m.staticBoxes, m.startFrame, m.bulletEngine));
  }
  reset(1);
}

Simulation::Simulation(const robot::Robot& robot, const arena::Arena& arena, const SimConfig& config,
                       const arena::Pose2* start)
    : Simulation(std::make_shared<const Model>(robot, arena, config, start)) {}

Simulation::~Simulation() = default;

void Simulation::reset(std::uint64_t seed) {
  Impl& s = *impl_;
  s.engine.reset();
  for (std::size_t j = 0; j < s.m.robot.joints.size(); ++j)
    s.engine.setMotor(static_cast<int>(j), s.m.robot.joints[j].active, 0, s.m.jointImpulse(j));
  s.rng.seedWith(seed);
  std::fill(s.targets.begin(), s.targets.end(), 0.0);
  s.episodeSteps = 0;
  s.valid = true;
  s.invalidReason.clear();
  s.prevCoreVelocity.setZero();
  s.coreVelocity.setZero();
  s.imuStarted = false;
  s.imuAcceleration.setZero();
  s.imuTurnRate.setZero();
  s.updateSensors(false);
  // RoboGen steps the world once before its brain first acts, the servos holding their zero position
  // (src/Simulator.cpp); the brain's clock starts after that step.
  for (int i = 0; i < s.m.config.holdSteps; ++i) {
    if (!stepPhysics()) break;
  }
  s.episodeSteps = 0;
}

const Model& Simulation::model() const {
  return *impl_->owner;
}
int Simulation::inputCount() const {
  return static_cast<int>(impl_->sensors.size());
}
int Simulation::motorCount() const {
  return static_cast<int>(impl_->targets.size());
}
int Simulation::bodyCount() const {
  return static_cast<int>(impl_->bodyCount());
}
const SimConfig& Simulation::config() const {
  return impl_->m.config;
}
std::span<const double> Simulation::sensors() const {
  if (impl_->sensorsStale) impl_->updateSensors(true);
  return impl_->sensors;
}

void Simulation::setMotorTargets(std::span<const double> outputs) {
  Impl& s = *impl_;
  if (outputs.size() != s.targets.size())
    throw Error("setMotorTargets: expected " + std::to_string(s.targets.size()) + " outputs, got " +
                std::to_string(outputs.size()));
  const double noise = s.m.config.noise.motorFraction;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    double out = outputs[i];
    if (noise > 0) out += s.rng.uniform(-noise, noise) * out;
    out = std::clamp(out, 0.0, 1.0);
    if (s.m.motorRotation[i]) {
      // RoboGen's RotationMotor: 0..1 asks for -2π..2π rad/s; below 1e-5 rad/s it holds still.
      const double v = (out * 2.0 - 1.0) * body::dims::kRotationMaxSpeed;
      s.targets[i] = std::abs(v) < 1e-5 ? 0.0 : v;
    } else {
      s.targets[i] = (out * 2.0 - 1.0) * s.m.rangeRad;
    }
  }
}

bool Simulation::stepPhysics() {
  Impl& s = *impl_;
  if (!s.valid) return false;
  const ServoConfig& servo = s.m.config.servo;
  // RoboGen's servo: proportional velocity control, the motor impulse capped by the servo torque.
  // A rotational motor: the asked-for speed, capped by its torque.
  for (std::size_t m = 0; m < s.targets.size(); ++m) {
    const auto joint = static_cast<std::size_t>(s.m.robot.motorJoints[m]);
    const bool rotation = s.m.motorRotation[m] != 0;
    const double v = rotation
                         ? s.targets[m]
                         : std::clamp(-servo.proportionalGain * (s.hingeAngle(joint) - s.targets[m]) / s.m.dt,
                                      -servo.maxVelocity, servo.maxVelocity);
    const btScalar impulse = rotation ? s.m.rotationImpulse : s.m.maxImpulse;
    s.engine.setMotor(static_cast<int>(joint), true, static_cast<float>(v), impulse);
  }
  s.engine.step();
  ++s.episodeSteps;
  ++s.totalSteps;
  s.checkDivergence();
  if (!s.valid) return false;
  // The IMU's velocities, kept every step so the sensors themselves are computed only when read.
  if (s.m.robogenSensors) {
    s.trackImu();
  } else {
    s.prevCoreVelocity = s.coreVelocity;
    s.coreVelocity = s.imuVelocity();
  }
  s.sensorsStale = true;
  return true;
}

bool Simulation::stepControl() {
  const int n = impl_->m.config.stepsPerControl();
  for (int i = 0; i < n; ++i) {
    if (!stepPhysics()) return false;
  }
  return true;
}

double Simulation::time() const {
  return static_cast<double>(impl_->episodeSteps) * impl_->m.dt;
}

CorePose Simulation::corePose() const {
  const Impl& s = *impl_;
  const btTransform t = s.framePose(s.m.robot.core, s.m.coreInBody);
  const btMatrix3x3& r = t.getBasis();
  return {t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z(), std::atan2(r[1][0], r[0][0])};
}

bool Simulation::valid() const {
  return impl_->valid;
}
const std::string& Simulation::invalidReason() const {
  return impl_->invalidReason;
}

std::vector<double> Simulation::jointAngles() const {
  std::vector<double> out;
  out.reserve(impl_->targets.size());
  for (int j : impl_->m.robot.motorJoints) out.push_back(impl_->hingeAngle(static_cast<std::size_t>(j)));
  return out;
}

void Simulation::linkPoses(std::vector<LinkPose>& out) const {
  const Impl& s = *impl_;
  for (std::size_t i = 0; i < s.m.robot.links.size(); ++i) {
    const btTransform t = s.framePose(s.m.robot.links[i], s.m.linkInBody[i]);
    const btQuaternion q = t.getRotation();
    out.push_back({static_cast<float>(t.getOrigin().x()), static_cast<float>(t.getOrigin().y()),
                   static_cast<float>(t.getOrigin().z()), static_cast<float>(q.w()),
                   static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
  }
}

std::uint64_t Simulation::physicsSteps() const {
  return impl_->totalSteps;
}

}  // namespace recolab::sim
