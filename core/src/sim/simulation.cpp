// SPDX-License-Identifier: GPL-3.0-or-later
// Simulation: the robot model, sensors, servos and divergence checks over one of two engines
// (SimConfig::engine), driven through one interface (engine.hpp): ReCoLab's RobotEngine (robot_engine.hpp,
// the default) or the Bullet world (bullet_engine.hpp). Layout of one step (stepPhysics): servo commands ->
// the engine's step -> divergence check; the sensors are computed when next read. IR and light rays are
// exact slab tests against the arena's and the robot's boxes (raycast.hpp), whichever engine runs.
// No Bullet type leaves core/src/sim.

#include "recolab/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "bullet_math.hpp"
#include "engine.hpp"
#include "raycast.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/rng.hpp"
#include "robot_model.hpp"

namespace recolab::sim {

namespace {

using detail::bt;
using detail::RobotModel;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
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

// Surfaces: Bullet multiplies the two frictions of a contact, so robot parts carry 1 and the arena's
// floor/walls carry arena.friction; the contact then uses exactly the arena's value.
constexpr double kRobotFriction = 1.0;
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
  SimConfig config;
  RobotModel model;
  arena::Arena arena;
  Isometry3d startFrame = Isometry3d::Identity();  // robot frame in the world at the start

  detail::Engine engine;  // SimConfig::engine's

  // Per-episode state.
  Rng rng{1};
  std::vector<double> targets;  // rad, per motor
  std::vector<double> sensors;  // IoLayout order, valid when !sensorsStale
  bool sensorsStale = false;    // a step has run since `sensors` was computed
  // Velocity of the core's IMU point at the end of the last step and of the one before (the accelerometer
  // differentiates them); kept every step, so the sensors themselves are computed only when read.
  btVector3 coreVelocity{0, 0, 0}, prevCoreVelocity{0, 0, 0};
  // RoboGen's sensor models (Robogen bodies): the IMU differentiates the core's position twice and its
  // attitude once, step by step (src/model/sensors/ImuSensor.cpp), starting at the first step; light sensors
  // see an ambient 0.04; IR rays hit the robot's own parts too.
  bool robogenSensors = false;
  bool imuStarted = false;
  btVector3 imuPosition{0, 0, 0}, imuSpeed{0, 0, 0}, imuAcceleration{0, 0, 0}, imuTurnRate{0, 0, 0};
  btQuaternion imuAttitude = btQuaternion::getIdentity();
  std::uint64_t episodeSteps = 0;
  std::uint64_t totalSteps = 0;
  bool valid = true;
  std::string invalidReason;

  // Derived constants.
  double dt = 0.005;
  double rangeRad = 0.0;
  btScalar maxImpulse = 0;          // a servo's, per step
  btScalar rotationImpulse = 0;     // a rotational motor's, per step
  std::size_t imuInputs = 0;        // 6, or 0 for a CoreComponentNoIMU
  std::vector<char> motorRotation;  // per motor: rotational (velocity-driven), not a servo
  btScalar jointImpulse(std::size_t joint) const {
    return model.joints[joint].rotation ? rotationImpulse : maxImpulse;
  }

  // The arena's walls and obstacles as boxes, for the engine and the ray casts (the floor is the plane
  // z = 0).
  void buildArena() {
    if (arena.wallHeight > 0) {
      const double h = arena.wallHeight, t = arena.wallThickness;
      const double hx = arena.sizeX / 2, hy = arena.sizeY / 2;
      // Walls stand just outside the arena and overlap at the corners so nothing slips out diagonally.
      const Vector3d xHalf{t / 2, hy + t, h / 2}, yHalf{hx + t, t / 2, h / 2};
      for (double s : {-1.0, 1.0}) {
        const Vector3d xc{s * (hx + t / 2), 0, h / 2}, yc{0, s * (hy + t / 2), h / 2};
        staticBoxes.push_back({xc, Eigen::Matrix3d::Identity(), xHalf});
        staticBoxes.push_back({yc, Eigen::Matrix3d::Identity(), yHalf});
      }
    }
    for (const auto& o : arena.obstacles) {
      const Vector3d half{o.sizeX / 2, o.sizeY / 2, o.sizeZ / 2}, center{o.x, o.y, o.sizeZ / 2};
      const Eigen::Matrix3d rot = Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix();
      staticBoxes.push_back({center, rot, half});
    }
  }

  void fail(const std::string& what) {
    valid = false;
    std::ostringstream s;
    s << "t=" << static_cast<double>(episodeSteps) * dt << " s (step " << episodeSteps << "): " << what;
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
  // transparent. Needs bodyPoses up to date.
  double readIr(const Isometry3d& frame, int sensorPart) const {
    const Vector3d o = frame.translation();
    const Vector3d d = frame.linear().col(0);
    double best = detail::rayFloor(o, d, kIrRange);
    for (const auto& b : staticBoxes) best = std::min(best, detail::rayBox(o, d, kIrRange, b));
    if (robogenSensors) best = std::min(best, robotHit(o, d, kIrRange, sensorPart));
    return best <= kIrRange ? 1.0 - best / kIrRange : 0.0;
  }

  // Distance along the ray from `o` (unit `d`) to the nearest box of the robot not of part `skipPart`, within
  // `range` (> range: none). Needs bodyPoses up to date.
  double robotHit(const Vector3d& o, const Vector3d& d, double range, int skipPart) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < bodyPoses.size(); ++i) {
      const Isometry3d& t = bodyPoses[i];
      for (const auto& mb : model.bodies[i].boxes) {
        if (mb.part == skipPart) continue;
        const detail::RayBox box{t * mb.pose.translation(), t.linear() * mb.pose.linear(), mb.halfExtents};
        best = std::min(best, detail::rayBox(o, d, range, box));
      }
    }
    return best;
  }

  // True if anything but the sensor part itself lies on the segment from `o` along unit `d` for `dist`.
  bool occluded(const Vector3d& o, const Vector3d& d, double dist, int sensorPart) const {
    if (detail::rayFloor(o, d, dist) < dist) return true;
    for (const auto& b : staticBoxes) {
      if (detail::rayBox(o, d, dist, b) < dist) return true;
    }
    return robotHit(o, d, dist, sensorPart) < dist;
  }

  // Light: RoboGen's model, summed over the arena's lights and clamped to [0, 1].
  double readLight(const Isometry3d& frame, int sensorPart) const {
    double total = robogenSensors ? kRobogenAmbientLight : 0.0;
    const Vector3d o = frame.translation();
    const Vector3d axis = frame.linear().col(0);
    for (const auto& light : arena.lights) {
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
    const auto coreBody = static_cast<std::size_t>(model.core.body);
    const btVector3 rel = bodyPose(coreBody).getBasis() * coreInBody.getOrigin();
    return bodyVelocity(coreBody) + bodyAngularVelocity(coreBody).cross(rel);
  }

  // RoboGen's IMU, once per physics step: finite differences of the core's position (velocity, then
  // acceleration) and of its attitude (turn rate in the core's previous frame), from the first step on.
  void trackImu() {
    const btTransform core = framePose(model.core, coreInBody);
    const btVector3 p = core.getOrigin();
    const btQuaternion q = core.getRotation();
    const auto step = static_cast<btScalar>(dt);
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
    if (config.acosTurnRate) {           // physics revision 4 and earlier (SimConfig::acosTurnRate)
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
    const auto coreBody = static_cast<std::size_t>(model.core.body);
    const btTransform& corePose = bodyPose(coreBody);
    const btTransform coreWorld = corePose * coreInBody;
    const btVector3 accel = robogenSensors ? imuAcceleration
                            : measure      ? (coreVelocity - prevCoreVelocity) / static_cast<btScalar>(dt)
                                           : btVector3(0, 0, 0);
    // Specific force: what an accelerometer feels (acceleration minus gravity), in the core's frame.
    const btVector3 f =
        coreWorld.getBasis().transpose() * (accel + btVector3(0, 0, static_cast<btScalar>(config.gravity)));
    // Turn rate in the core's frame (RoboGen's is already in the core's frame of the step before).
    const btVector3 w =
        robogenSensors ? imuTurnRate : coreWorld.getBasis().transpose() * bodyAngularVelocity(coreBody);
    if (imuInputs) {
      sensors[0] = f.x();
      sensors[1] = f.y();
      sensors[2] = f.z();
      sensors[3] = w.x();
      sensors[4] = w.y();
      sensors[5] = w.z();
    }
    if (!model.sensors.empty()) {
      for (std::size_t i = 0; i < bodyPoses.size(); ++i) bodyPoses[i] = eigen(bodyPose(i));
    }
    for (std::size_t i = 0; i < model.sensors.size(); ++i) {
      const auto& s = model.sensors[i];
      const Isometry3d frame = bodyPoses[static_cast<std::size_t>(s.frame.body)] * s.frame.inBody;
      sensors[imuInputs + i] =
          s.type == body::PartType::IrSensor ? readIr(frame, s.part) : readLight(frame, s.part);
    }
    if (config.noise.sensorSigma > 0) {
      for (double& x : sensors) x += rng.normal(0.0, config.noise.sensorSigma);
    }
  }

  void checkDivergence() {
    const double maxV2 = config.maxLinearVelocity * config.maxLinearVelocity;
    const double maxW2 = config.maxAngularVelocity * config.maxAngularVelocity;
    for (std::size_t i = 0; i < bodyCount(); ++i) {
      const btVector3& p = bodyPose(i).getOrigin();
      const btVector3& v = bodyVelocity(i);
      const btVector3& w = bodyAngularVelocity(i);
      const std::string& label = model.bodies[i].label;
      if (!finite(p) || !finite(v) || !finite(w)) {
        fail("part '" + label + "': position or velocity is not finite");
        return;
      }
      if (v.length2() > maxV2) {
        fail("part '" + label + "': linear velocity " + std::to_string(v.length()) + " m/s exceeds " +
             std::to_string(config.maxLinearVelocity) + " m/s");
        return;
      }
      if (w.length2() > maxW2) {
        fail("part '" + label + "': angular velocity " + std::to_string(w.length()) + " rad/s exceeds " +
             std::to_string(config.maxAngularVelocity) + " rad/s");
        return;
      }
    }
    const double maxSep2 = config.maxSeparation * config.maxSeparation;
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      btVector3 a, b;
      hingePivots(j, a, b);
      const double sep2 = (a - b).length2();
      if (!(sep2 <= maxSep2)) {
        fail("hinge '" + model.joints[j].partId + "': its two sides separated by " +
             std::to_string(std::sqrt(sep2)) + " m (limit " + std::to_string(config.maxSeparation) + " m)");
        return;
      }
    }
  }

  // Cached Bullet forms of the model's frames (converted once, not every step).
  std::vector<btTransform> linkInBody;
  btTransform coreInBody = btTransform::getIdentity();
  // Ray-cast geometry: the arena's boxes (world frame), and the robot bodies' poses of the current step.
  std::vector<detail::RayBox> staticBoxes;
  std::vector<Isometry3d> bodyPoses;
};

Simulation::Simulation(const robot::Robot& robot, const arena::Arena& arena, const SimConfig& config,
                       const arena::Pose2* start)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.config = config;
  s.arena = arena;
  if (!(config.timeStep > 0) || !(config.actuationHz > 0) || !std::isfinite(config.timeStep))
    throw Error("simulation config: timeStep and actuationHz must be positive");
  if (!(config.solverIterations >= 1)) throw Error("simulation config: solverIterations must be at least 1");
  if (!(config.jointIterations >= 1)) throw Error("simulation config: jointIterations must be at least 1");
  if (!(config.holdSteps >= 0)) throw Error("simulation config: holdSteps must not be negative");
  s.model = detail::buildRobotModel(robot.body);
  s.robogenSensors = robot.body.model == body::BodyModel::Robogen;
  s.dt = config.timeStep;
  s.rangeRad = config.servo.rangeDeg * kDegToRad;
  s.maxImpulse = static_cast<btScalar>(config.servo.maxTorque * config.timeStep);
  s.rotationImpulse = static_cast<btScalar>(body::dims::kRotationMaxTorque * config.timeStep);

  const arena::Pose2 pose = start ? *start : arena.start();
  s.startFrame = Isometry3d::Identity();
  s.startFrame.translate(Vector3d(pose.x, pose.y, config.startHeight - s.model.minZ));
  s.startFrame.rotate(Eigen::AngleAxisd(pose.yaw, Vector3d::UnitZ()));

  s.coreInBody = bt(s.model.core.inBody);
  for (const auto& link : s.model.links) s.linkInBody.push_back(bt(link.inBody));
  s.targets.assign(s.model.motorJoints.size(), 0.0);
  s.imuInputs = s.model.hasImu ? static_cast<std::size_t>(body::kImuInputs) : 0;
  s.sensors.assign(s.imuInputs + s.model.sensors.size(), 0.0);
  for (int j : s.model.motorJoints)
    s.motorRotation.push_back(s.model.joints[static_cast<std::size_t>(j)].rotation ? 1 : 0);
  s.bodyPoses.assign(s.model.bodies.size(), Isometry3d::Identity());
  s.buildArena();
  if (config.engine == Engine::Robot) {
    detail::EngineParams params;
    params.timeStep = static_cast<float>(config.timeStep);
    params.gravity = static_cast<float>(config.gravity);
    params.iterations = config.solverIterations;
    params.jointSweeps = config.jointIterations;
    params.directJoints =
        config.jointSolver == JointSolver::Direct || config.jointSolver == JointSolver::Articulated;
    params.articulatedRows = config.jointSolver == JointSolver::Articulated;
    params.selfCollision = config.selfCollision;
    if (robot.body.model == body::BodyModel::Robogen) {
      // RoboGen's contacts (utils/RobogenCollision.cpp) and joint error reduction (dWorldSetERP 0.1).
      params.robogenContacts = true;
      params.freshContacts = config.contactPoints == ContactPoints::Fresh;
      params.erp = detail::robogen::kJointErp;
      params.odeFriction = config.frictionBounds == FrictionBounds::Ode;
    }
    params.floorFriction = static_cast<float>(kRobotFriction * arena.friction);
    params.robotFriction = static_cast<float>(kRobotFriction * kRobotFriction);
    s.engine = detail::Engine(
        std::make_unique<detail::RobotEngine>(s.model, s.staticBoxes, bt(s.startFrame), params));
  } else {
    detail::BulletParams params;
    params.timeStep = static_cast<float>(config.timeStep);
    params.gravity = static_cast<float>(config.gravity);
    params.iterations = config.solverIterations;
    params.jointSweeps = config.jointIterations;
    params.arenaFriction = static_cast<float>(arena.friction);
    params.robotFriction = static_cast<float>(kRobotFriction);
    params.selfCollision = config.selfCollision;
    params.robogenContacts =
        robot.body.model == body::BodyModel::Robogen && config.bulletContacts == BulletContacts::Robogen;
    s.engine =
        detail::Engine(std::make_unique<detail::BulletEngine>(s.model, s.staticBoxes, s.startFrame, params));
  }
  reset(1);
}

Simulation::~Simulation() = default;

void Simulation::reset(std::uint64_t seed) {
  Impl& s = *impl_;
  s.engine.reset();
  for (std::size_t j = 0; j < s.model.joints.size(); ++j)
    s.engine.setMotor(static_cast<int>(j), s.model.joints[j].active, 0, s.jointImpulse(j));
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
  for (int i = 0; i < s.config.holdSteps; ++i) {
    if (!stepPhysics()) break;
  }
  s.episodeSteps = 0;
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
  return impl_->config;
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
  const double noise = s.config.noise.motorFraction;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    double out = outputs[i];
    if (noise > 0) out += s.rng.uniform(-noise, noise) * out;
    out = std::clamp(out, 0.0, 1.0);
    if (s.motorRotation[i]) {
      // RoboGen's RotationMotor: 0..1 asks for -2π..2π rad/s; below 1e-5 rad/s it holds still.
      const double v = (out * 2.0 - 1.0) * body::dims::kRotationMaxSpeed;
      s.targets[i] = std::abs(v) < 1e-5 ? 0.0 : v;
    } else {
      s.targets[i] = (out * 2.0 - 1.0) * s.rangeRad;
    }
  }
}

bool Simulation::stepPhysics() {
  Impl& s = *impl_;
  if (!s.valid) return false;
  const ServoConfig& servo = s.config.servo;
  // RoboGen's servo: proportional velocity control, the motor impulse capped by the servo torque.
  // A rotational motor: the asked-for speed, capped by its torque.
  for (std::size_t m = 0; m < s.targets.size(); ++m) {
    const auto joint = static_cast<std::size_t>(s.model.motorJoints[m]);
    const bool rotation = s.motorRotation[m] != 0;
    const double v = rotation
                         ? s.targets[m]
                         : std::clamp(-servo.proportionalGain * (s.hingeAngle(joint) - s.targets[m]) / s.dt,
                                      -servo.maxVelocity, servo.maxVelocity);
    const btScalar impulse = rotation ? s.rotationImpulse : s.maxImpulse;
    s.engine.setMotor(static_cast<int>(joint), true, static_cast<float>(v), impulse);
  }
  s.engine.step();
  ++s.episodeSteps;
  ++s.totalSteps;
  s.checkDivergence();
  if (!s.valid) return false;
  // The IMU's velocities, kept every step so the sensors themselves are computed only when read.
  if (s.robogenSensors) {
    s.trackImu();
  } else {
    s.prevCoreVelocity = s.coreVelocity;
    s.coreVelocity = s.imuVelocity();
  }
  s.sensorsStale = true;
  return true;
}

bool Simulation::stepControl() {
  const int n = impl_->config.stepsPerControl();
  for (int i = 0; i < n; ++i) {
    if (!stepPhysics()) return false;
  }
  return true;
}

double Simulation::time() const {
  return static_cast<double>(impl_->episodeSteps) * impl_->dt;
}

CorePose Simulation::corePose() const {
  const Impl& s = *impl_;
  const btTransform t = s.framePose(s.model.core, s.coreInBody);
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
  for (int j : impl_->model.motorJoints) out.push_back(impl_->hingeAngle(static_cast<std::size_t>(j)));
  return out;
}

void Simulation::linkPoses(std::vector<LinkPose>& out) const {
  const Impl& s = *impl_;
  for (std::size_t i = 0; i < s.model.links.size(); ++i) {
    const btTransform t = s.framePose(s.model.links[i], s.linkInBody[i]);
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
