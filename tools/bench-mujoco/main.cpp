// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-bench-mujoco: ReCoLab's robot engine against MuJoCo on the same robot, controller and arena.
// Builds the MJCF of the robot from ReCoLab's own physics model (mjcf.hpp), drives both engines with the
// robot's brain at the same actuation rate (MuJoCo's sensors emulated from its body state as ReCoLab
// computes them), checks that the two trajectories agree over the first second, and times both for the
// same simulated time, alternating the engines in one process. See README.md.

#include <mujoco/mujoco.h>
#include <time.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bench_reference.hpp"
#include "mjcf.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/brain/network.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "sim/raycast.hpp"
#include "sim/robot_model.hpp"

namespace recolab::bench {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Sensor constants of sim::Simulation (simulation.cpp).
constexpr double kIrRange = 0.255;
constexpr double kRobogenAmbientLight = 0.04;
constexpr double kLightSlope = 0.26530016;
constexpr double kLightOffset = 4.80599073;
constexpr double kLightDistanceScale = 0.15634027;
constexpr double kLightCutoffDeg = 42.0;

// Agreement over the first second (README.md, "Tolerance"): RMS over the control steps of the core's
// position difference at most 10 mm plus 10 % of the distance ReCoLab's core travels in that time, and RMS
// of the hinge-angle difference over every servo at most 10 degrees.
constexpr double kComparePositionFloor = 0.010;  // m
constexpr double kComparePositionShare = 0.10;
constexpr double kCompareAngleTolerance = 10.0;  // degrees
// The servos' rotor inertia (MjcfOptions::armature), kg·m²: what lets a velocity actuator hold a servo's
// stiffness at 5 ms with explicit Euler (README.md, "Servo").
constexpr double kDefaultArmature = 2e-4;

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// ---- MuJoCo side --------------------------------------------------------------------------------------

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

std::unique_ptr<mjModel, ModelDeleter> compile(const std::string& xml) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "recolab.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw Error("MuJoCo: cannot make the in-memory MJCF file");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[i]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  if (!m) throw Error(std::string("MuJoCo rejected the generated MJCF: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

struct Pose {
  double x = 0, y = 0, z = 0, yaw = 0;
};

// One robot in MuJoCo with ReCoLab's control loop around it (sim::Simulation and sim::runEpisode).
class MujocoRobot {
 public:
  MujocoRobot(const robot::Robot& robot, const sim::detail::RobotModel& model, const arena::Arena& arena,
              const sim::SimConfig& config, const MjcfOptions& options)
      : model_(model), arena_(arena), config_(config), net_(robot.brain) {
    if (robot.body.model != body::BodyModel::Robogen)
      throw Error("robot '" + robot.name +
                  "': only bodies of the Robogen model are benchmarked against MuJoCo");
    mjcf_ = writeMjcf(model, startFrame(model, arena, config), arena, config, options);
    m_ = compile(mjcf_.xml);
    d_.reset(mj_makeData(m_.get()));
    for (std::size_t k = 0; k < model.motorJoints.size(); ++k) {
      const std::string name = "j" + std::to_string(model.motorJoints[k]);
      const int j = mj_name2id(m_.get(), mjOBJ_JOINT, name.c_str());
      if (j < 0) throw Error("MuJoCo model lacks joint " + name);
      motorQpos_.push_back(m_->jnt_qposadr[j]);
    }
    for (std::size_t g = 0; g < mjcf_.geomPart.size(); ++g) {
      const std::string name = "g" + std::to_string(g);
      robotGeoms_.push_back(mj_name2id(m_.get(), mjOBJ_GEOM, name.c_str()));
    }
    for (const auto& o : arena.obstacles) {
      staticBoxes_.push_back({Vector3d(o.x, o.y, o.sizeZ / 2),
                              Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix(),
                              Vector3d(o.sizeX / 2, o.sizeY / 2, o.sizeZ / 2)});
    }
    for (int g = 0; g < m_->ngeom; ++g) {
      const char* n = mj_id2name(m_.get(), mjOBJ_GEOM, g);
      if (n && std::string(n).rfind("wall", 0) == 0) {
        Quaterniond q(m_->geom_quat[4 * g], m_->geom_quat[4 * g + 1], m_->geom_quat[4 * g + 2],
                      m_->geom_quat[4 * g + 3]);
        staticBoxes_.push_back(
            {Vector3d(m_->geom_pos[3 * g], m_->geom_pos[3 * g + 1], m_->geom_pos[3 * g + 2]),
             q.toRotationMatrix(),
             Vector3d(m_->geom_size[3 * g], m_->geom_size[3 * g + 1], m_->geom_size[3 * g + 2])});
      }
    }
    targets_.assign(model.motorJoints.size(), 0.0);
    sensors_.assign(static_cast<std::size_t>(body::kImuInputs) + model.sensors.size(), 0.0);
    outputs_.assign(model.motorJoints.size(), 0.5);
    stepsPerControl_ = config.stepsPerControl();
    rangeRad_ = config.servo.rangeDeg * kDegToRad;
    if (net_.inputCount() != static_cast<int>(sensors_.size()) ||
        net_.outputCount() != static_cast<int>(targets_.size()))
      throw Error("robot '" + robot.name + "': its brain has " + std::to_string(net_.inputCount()) +
                  " inputs and " + std::to_string(net_.outputCount()) + " outputs, the body " +
                  std::to_string(sensors_.size()) + " sensor values and " + std::to_string(targets_.size()) +
                  " motors");
  }

  const mjModel& model() const { return *m_; }
  mjData& data() { return *d_; }
  const Mjcf& mjcf() const { return mjcf_; }

  // The episode's start (Simulation::reset and runEpisode's first lines): rest pose, servos at zero, the
  // hold steps, the brain's clock at 0.
  void reset() {
    mj_resetData(m_.get(), d_.get());
    mj_forward(m_.get(), d_.get());
    std::fill(targets_.begin(), targets_.end(), 0.0);
    imuStarted_ = false;
    imuAcceleration_.setZero();
    imuTurnRate_.setZero();
    for (int i = 0; i < config_.holdSteps; ++i) stepPhysics();
    steps_ = 0;
    net_.reset();
    std::fill(outputs_.begin(), outputs_.end(), 0.5);
  }

  // One control period: sense, think, act, then the physics steps.
  void stepControl() {
    readSensors();
    net_.step(sensors_, time(), outputs_);
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      targets_[i] = (std::clamp(outputs_[i], 0.0, 1.0) * 2.0 - 1.0) * rangeRad_;
    for (int i = 0; i < stepsPerControl_; ++i) stepPhysics();
  }

  double time() const { return static_cast<double>(steps_) * config_.timeStep; }
  std::uint64_t steps() const { return totalSteps_; }
  long long solverIterations() const { return solverIterations_; }
  long long contacts() const { return contacts_; }
  int maxSolverIterations() const { return maxSolverIterations_; }
  /// Measure CPU time inside mj_step from now on (costs two clock reads a step).
  void timeSteps(bool on) { timeSteps_ = on; }
  double stepSeconds() const { return stepSeconds_; }

  Pose corePose() const {
    const Isometry3d c = coreFrame();
    return {c.translation().x(), c.translation().y(), c.translation().z(),
            std::atan2(c.linear()(1, 0), c.linear()(0, 0))};
  }
  std::vector<double> jointAngles() const {
    std::vector<double> a;
    for (int q : motorQpos_) a.push_back(d_->qpos[q]);
    return a;
  }
  bool finite() const {
    for (int i = 0; i < m_->nq; ++i) {
      if (!std::isfinite(d_->qpos[i])) return false;
    }
    return true;
  }

 private:
  // The servo law of sim::Simulation::stepPhysics, then one MuJoCo step and the IMU's finite differences.
  void stepPhysics() {
    const sim::ServoConfig& servo = config_.servo;
    const double dt = config_.timeStep;
    for (std::size_t k = 0; k < targets_.size(); ++k) {
      const double angle = d_->qpos[motorQpos_[k]];
      d_->ctrl[k] = std::clamp(-servo.proportionalGain * (angle - targets_[k]) / dt, -servo.maxVelocity,
                               servo.maxVelocity);
    }
    const double t0 = timeSteps_ ? cpuSeconds() : 0.0;
    mj_step(m_.get(), d_.get());
    if (timeSteps_) stepSeconds_ += cpuSeconds() - t0;
    solverIterations_ += d_->solver_iter;
    maxSolverIterations_ = std::max(maxSolverIterations_, d_->solver_iter);
    contacts_ += d_->ncon;
    ++steps_;
    ++totalSteps_;
    trackImu();
  }

  // The core part's frame from the free joint's state (mj_step leaves positions of the state it started
  // from in xpos, so the new state is read from qpos).
  Isometry3d coreFrame() const {
    Isometry3d body = Isometry3d::Identity();
    body.translation() = Vector3d(d_->qpos[0], d_->qpos[1], d_->qpos[2]);
    body.linear() =
        Quaterniond(d_->qpos[3], d_->qpos[4], d_->qpos[5], d_->qpos[6]).normalized().toRotationMatrix();
    return body * model_.core.inBody;
  }

  // sim::Simulation's trackImu: finite differences of the core's position and attitude every step.
  void trackImu() {
    const Isometry3d core = coreFrame();
    const Vector3d p = core.translation();
    const Quaterniond q(core.linear());
    const double dt = config_.timeStep;
    if (!imuStarted_) {
      imuStarted_ = true;
      imuPosition_ = p;
      imuAttitude_ = q;
      imuSpeed_.setZero();
      imuAcceleration_.setZero();
      imuTurnRate_.setZero();
      return;
    }
    const Vector3d v = (p - imuPosition_) / dt;
    imuAcceleration_ = (v - imuSpeed_) / dt;
    imuSpeed_ = v;
    imuPosition_ = p;
    Quaterniond turn = imuAttitude_.inverse() * q;
    imuAttitude_ = q;
    if (turn.w() < 0) turn.coeffs() = -turn.coeffs();
    const Vector3d axis = turn.vec();
    const double n = axis.norm();
    imuTurnRate_ = n > 0 ? Vector3d(axis * (2.0 * std::atan2(n, turn.w()) / (n * dt))) : Vector3d::Zero();
  }

  Isometry3d geomPose(int g) const {
    Isometry3d t = Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      t.translation()[i] = d_->geom_xpos[3 * g + i];
      for (int k = 0; k < 3; ++k) t.linear()(i, k) = d_->geom_xmat[9 * g + 3 * i + k];
    }
    return t;
  }

  double robotHit(const Vector3d& o, const Vector3d& dir, double range, int skipPart) const {
    double best = sim::detail::kNoHit;
    for (std::size_t i = 0; i < robotGeoms_.size(); ++i) {
      if (mjcf_.geomPart[i] == skipPart) continue;
      const int g = robotGeoms_[i];
      const Isometry3d t = geomPose(g);
      const sim::detail::RayBox box{
          t.translation(), t.linear(),
          Vector3d(m_->geom_size[3 * g], m_->geom_size[3 * g + 1], m_->geom_size[3 * g + 2])};
      best = std::min(best, sim::detail::rayBox(o, dir, range, box));
    }
    return best;
  }

  // The sensor vector as sim::Simulation::updateSensors computes it (no noise).
  void readSensors() {
    const Isometry3d core = coreFrame();
    const Vector3d& accel = imuAcceleration_;
    const Vector3d& turn = imuTurnRate_;
    const Vector3d f = core.linear().transpose() * (accel + Vector3d(0, 0, config_.gravity));
    sensors_[0] = f.x();
    sensors_[1] = f.y();
    sensors_[2] = f.z();
    sensors_[3] = turn.x();
    sensors_[4] = turn.y();
    sensors_[5] = turn.z();
    if (model_.sensors.empty()) return;
    mj_kinematics(m_.get(), d_.get());  // geom and site poses of the current state
    for (std::size_t i = 0; i < model_.sensors.size(); ++i) {
      const auto& s = model_.sensors[i];
      const Isometry3d body = bodyPose(s.frame.body);
      const Isometry3d frame = body * s.frame.inBody;
      sensors_[static_cast<std::size_t>(body::kImuInputs) + i] =
          s.type == body::PartType::IrSensor ? readIr(frame, s.part) : readLight(frame, s.part);
    }
  }

  Isometry3d bodyPose(int modelBody) const {
    const int b = modelBody + 1;  // MuJoCo body 0 is the world; robot bodies follow in model order
    Isometry3d t = Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      t.translation()[i] = d_->xpos[3 * b + i];
      for (int k = 0; k < 3; ++k) t.linear()(i, k) = d_->xmat[9 * b + 3 * i + k];
    }
    return t;
  }

  double readIr(const Isometry3d& frame, int part) const {
    const Vector3d o = frame.translation(), dir = frame.linear().col(0);
    double best = sim::detail::rayFloor(o, dir, kIrRange);
    for (const auto& b : staticBoxes_) best = std::min(best, sim::detail::rayBox(o, dir, kIrRange, b));
    best = std::min(best, robotHit(o, dir, kIrRange, part));
    return best <= kIrRange ? 1.0 - best / kIrRange : 0.0;
  }

  double readLight(const Isometry3d& frame, int part) const {
    double total = kRobogenAmbientLight;
    const Vector3d o = frame.translation(), axis = frame.linear().col(0);
    for (const auto& light : arena_.lights) {
      Vector3d dir = Vector3d(light.x, light.y, light.z) - o;
      const double dist = dir.norm();
      if (!(dist > 0.0)) continue;
      dir /= dist;
      const double deg = std::acos(std::clamp(axis.dot(dir), -1.0, 1.0)) * kRadToDeg;
      if (deg >= kLightCutoffDeg) continue;
      bool blocked = sim::detail::rayFloor(o, dir, dist) < dist || robotHit(o, dir, dist, part) < dist;
      for (const auto& b : staticBoxes_) blocked = blocked || sim::detail::rayBox(o, dir, dist, b) < dist;
      if (blocked) continue;
      total += light.intensity * (1.0 / (1.0 + std::exp(kLightSlope * deg - kLightOffset))) *
               std::min(1.0, kLightDistanceScale / (dist * dist));
    }
    return std::clamp(total, 0.0, 1.0);
  }

  const sim::detail::RobotModel& model_;
  const arena::Arena& arena_;
  sim::SimConfig config_;
  brain::Network net_;
  Mjcf mjcf_;
  std::unique_ptr<mjModel, ModelDeleter> m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  std::vector<int> motorQpos_, robotGeoms_;
  std::vector<sim::detail::RayBox> staticBoxes_;
  std::vector<double> targets_, sensors_, outputs_;
  int stepsPerControl_ = 8;
  double rangeRad_ = 0;
  bool imuStarted_ = false;
  Vector3d imuPosition_ = Vector3d::Zero(), imuSpeed_ = Vector3d::Zero(), imuAcceleration_ = Vector3d::Zero(),
           imuTurnRate_ = Vector3d::Zero();
  Quaterniond imuAttitude_ = Quaterniond::Identity();
  std::uint64_t steps_ = 0, totalSteps_ = 0;
  long long solverIterations_ = 0, contacts_ = 0;
  int maxSolverIterations_ = 0;
  bool timeSteps_ = false;  // measure the time inside mj_step (two clock reads a step)
  double stepSeconds_ = 0;
};

// The actuator gains: kv_i = s / (dt · (M⁻¹)_ii) at the start pose, with s such that the largest eigenvalue
// of dt · (M⁻¹ restricted to the motor dofs) · Kv is `target` (1: the fastest servo mode reaches its target
// velocity in one step, as ReCoLab's velocity-constraint motor does; explicit Euler is stable below 2).
std::vector<double> servoGains(const robot::Robot& robot, const sim::detail::RobotModel& model,
                               const arena::Arena& arena, const sim::SimConfig& config, MjcfOptions options,
                               double target) {
  if (model.motorJoints.empty()) return {};
  options.kv.clear();
  MujocoRobot probe(robot, model, arena, config, options);
  const mjModel& m = probe.model();
  mjData& d = probe.data();
  mj_resetData(&m, &d);
  mj_forward(&m, &d);
  const int nv = m.nv;
  Eigen::MatrixXd full(nv, nv);
  std::vector<mjtNum> dense(static_cast<std::size_t>(nv * nv));
  mj_fullM(&m, dense.data(), d.qM);
  for (int i = 0; i < nv; ++i) {
    for (int k = 0; k < nv; ++k) full(i, k) = dense[static_cast<std::size_t>(i * nv + k)];
  }
  const Eigen::MatrixXd inv = full.inverse();
  const auto n = static_cast<int>(model.motorJoints.size());
  Eigen::MatrixXd a(n, n);
  std::vector<int> dofs;
  for (int j : model.motorJoints) {
    const std::string name = "j" + std::to_string(j);
    dofs.push_back(m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, name.c_str())]);
  }
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k)
      a(i, k) = inv(dofs[static_cast<std::size_t>(i)], dofs[static_cast<std::size_t>(k)]);
  }
  Eigen::VectorXd kv(n);
  for (int i = 0; i < n; ++i) kv[i] = 1.0 / (config.timeStep * a(i, i));
  // Eigenvalues of dt·A·Kv equal those of the symmetric dt·Kv^½·A·Kv^½.
  const Eigen::VectorXd root = kv.cwiseSqrt();
  const Eigen::MatrixXd sym = config.timeStep * root.asDiagonal() * a * root.asDiagonal();
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym).eigenvalues().maxCoeff();
  kv *= target / largest;
  return {kv.data(), kv.data() + n};
}

// ---- The comparison and the timing ----------------------------------------------------------------------

struct Case {
  std::string name;
  robot::Robot robot;
  arena::Arena arena;
};

struct Trajectory {
  std::vector<Pose> core;
  std::vector<std::vector<double>> joints;
};

Trajectory recolabTrajectory(const Case& c, const sim::SimConfig& config, double seconds) {
  sim::Simulation s(c.robot, c.arena, config);
  sim::EvaluateOptions opt;
  opt.seconds = seconds;
  opt.recordSamples = true;
  const sim::EvaluationOutcome o = sim::runEpisode(s, c.robot.brain, opt);
  Trajectory t;
  for (const auto& smp : o.recording.samples) {
    t.core.push_back({smp.core.x, smp.core.y, smp.core.z, smp.core.yaw});
    t.joints.push_back(smp.joints);
  }
  return t;
}

Trajectory mujocoTrajectory(MujocoRobot& mj, const sim::SimConfig& config, double seconds) {
  const int steps = static_cast<int>(std::round(seconds / config.controlPeriod()));
  mj.reset();
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    mj.stepControl();
    t.core.push_back(mj.corePose());
    t.joints.push_back(mj.jointAngles());
  }
  return t;
}

struct Agreement {
  double positionRms = 0, positionMax = 0, angleRmsDeg = 0, angleMaxDeg = 0, yawRmsDeg = 0;
  double recolabTravel = 0, mujocoTravel = 0;
};

Agreement compare(const Trajectory& a, const Trajectory& b) {
  Agreement r;
  const std::size_t n = std::min(a.core.size(), b.core.size());
  double sp = 0, sa = 0, sy = 0;
  std::size_t na = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = a.core[i].x - b.core[i].x, dy = a.core[i].y - b.core[i].y,
                 dz = a.core[i].z - b.core[i].z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    sp += d2;
    r.positionMax = std::max(r.positionMax, std::sqrt(d2));
    const double yaw = std::remainder(a.core[i].yaw - b.core[i].yaw, 2 * std::numbers::pi);
    sy += yaw * yaw;
    for (std::size_t j = 0; j < a.joints[i].size() && j < b.joints[i].size(); ++j) {
      const double e = (a.joints[i][j] - b.joints[i][j]) * kRadToDeg;
      sa += e * e;
      r.angleMaxDeg = std::max(r.angleMaxDeg, std::abs(e));
      ++na;
    }
  }
  if (n > 0) {
    r.positionRms = std::sqrt(sp / static_cast<double>(n));
    r.yawRmsDeg = std::sqrt(sy / static_cast<double>(n)) * kRadToDeg;
    r.recolabTravel = std::hypot(a.core[n - 1].x - a.core[0].x, a.core[n - 1].y - a.core[0].y);
    r.mujocoTravel = std::hypot(b.core[n - 1].x - b.core[0].x, b.core[n - 1].y - b.core[0].y);
  }
  if (na > 0) r.angleRmsDeg = std::sqrt(sa / static_cast<double>(na));
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

std::string firstLine(const std::string& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "";
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct Options {
  std::vector<std::string> cases = {"starfish", "learn10"};
  std::string robotFile, arenaFile = "open";
  double seconds = 100.0, compareSeconds = 1.0;
  int repeats = 5;
  std::string writeMjcf;
  bool json = false, trace = false;
  MjcfOptions mjcf;
  double kvTarget = 1.0;
  double fixedKv = 0.0;  ///< > 0: this gain for every servo instead of servoGains
  Options() { mjcf.armature = kDefaultArmature; }
};

[[noreturn]] void usage(const std::string& why) {
  // --help: the usage on stdout, exit 0; a misuse: the reason and the usage on stderr, exit 2.
  std::ostream& out = why.empty() ? std::cout : std::cerr;
  if (!why.empty()) out << "recolab-bench-mujoco: " << why << "\n";
  out << "usage: recolab-bench-mujoco [--case starfish|learn10|all] [--robot FILE [--arena NAME|FILE]]\n"
      << "         [--seconds S] [--compare-seconds S] [--repeats N] [--write-mjcf FILE] [--json] [--trace]\n"
      << "         [--armature KGM2] [--kv-target X | --kv GAIN] [--integrator Euler|implicit]\n"
      << "         [--solref TIME DAMPING] [--iterations N] [--tolerance T] [--no-hinge-pairs]\n"
      << "See tools/bench-mujoco/README.md.\n";
  std::exit(why.empty() ? 0 : 2);
}

Options parse(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) usage(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto number = [&](int& i) {
    const std::string flag = argv[i];
    const std::string v = value(i);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) usage(flag + ": '" + v + "' is not a number");
    return x;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage("");
    } else if (a == "--case") {
      const std::string v = value(i);
      if (v == "all")
        o.cases = {"starfish", "learn10"};
      else if (v == "starfish" || v == "learn10")
        o.cases = {v};
      else
        usage("--case: '" + v + "' is not starfish, learn10 or all");
    } else if (a == "--robot") {
      o.robotFile = value(i);
      o.cases = {"file"};
    } else if (a == "--arena") {
      o.arenaFile = value(i);
    } else if (a == "--seconds") {
      o.seconds = number(i);
    } else if (a == "--compare-seconds") {
      o.compareSeconds = number(i);
    } else if (a == "--repeats") {
      o.repeats = static_cast<int>(number(i));
    } else if (a == "--write-mjcf") {
      o.writeMjcf = value(i);
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--kv") {
      o.fixedKv = number(i);
    } else if (a == "--integrator") {
      o.mjcf.integrator = value(i);
      if (o.mjcf.integrator != "Euler" && o.mjcf.integrator != "implicit")
        usage("--integrator: Euler or implicit");
    } else if (a == "--trace") {
      o.trace = true;
    } else if (a == "--no-hinge-pairs") {
      o.mjcf.hingePairs = false;
    } else if (a == "--armature") {
      o.mjcf.armature = number(i);
    } else if (a == "--kv-target") {
      o.kvTarget = number(i);
    } else if (a == "--solref") {
      o.mjcf.solrefTime = number(i);
      o.mjcf.solrefDamping = number(i);
    } else if (a == "--iterations") {
      o.mjcf.iterations = static_cast<int>(number(i));
    } else if (a == "--tolerance") {
      o.mjcf.tolerance = number(i);
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (!(o.seconds > 0) || !(o.compareSeconds > 0)) usage("--seconds and --compare-seconds must be positive");
  if (o.repeats < 1 || o.repeats > 100) usage("--repeats: must be in 1..100");
  if (!(o.kvTarget > 0 && o.kvTarget < 2)) usage("--kv-target: must be in (0, 2), explicit Euler's bound");
  if (o.mjcf.armature < 0) usage("--armature: must not be negative");
  if (o.mjcf.iterations < 1) usage("--iterations: must be at least 1");
  if (!(o.mjcf.solrefTime > 0) || !(o.mjcf.solrefDamping > 0))
    usage("--solref: both values must be positive");
  return o;
}

Case loadCase(const std::string& name, const Options& o) {
  Case c;
  c.name = name;
  if (name == "starfish") {
    c.robot = robot::loadRobot(std::string(RECOLAB_BENCH_SOURCE_DIR) +
                               "/tests/data/robogen/walkingStarfish/robot.json");
    c.arena = arena::loadArena(std::string(RECOLAB_BENCH_SOURCE_DIR) + "/tests/data/robogen/flat-arena.json");
  } else if (name == "learn10") {
    c.robot = cli::learningReferenceRobot(10);
    c.arena = arena::loadArena(resolveData("open", "arenas", ".json"));
  } else {
    c.robot = robot::loadRobot(o.robotFile);
    c.name = c.robot.name;
    c.arena = arena::loadArena(resolveData(o.arenaFile, "arenas", ".json"));
  }
  return c;
}

int run(const Options& o) {
  const sim::SimConfig config;  // ReCoLab's defaults: the robot engine, 5 ms, 25 Hz, RoboGen's servo
  const std::string machine = firstLine("/proc/cpuinfo", "model name");
  const std::string loadBefore = loadAverage();
  Json report;
  report["mujoco"] = mj_versionString();
  report["machine"] = machine;
  report["loadBefore"] = loadBefore;
  report["seconds"] = o.seconds;
  report["repeats"] = o.repeats;
  report["solver"] = {{"name", "Newton"},
                      {"iterations", o.mjcf.iterations},
                      {"tolerance", o.mjcf.tolerance},
                      {"integrator", o.mjcf.integrator},
                      {"cone", "pyramidal"},
                      {"solref", {o.mjcf.solrefTime, o.mjcf.solrefDamping}},
                      {"armature", o.mjcf.armature},
                      {"hingePairs", o.mjcf.hingePairs},
                      {"kvTarget", o.kvTarget}};
  bool allClose = true;
  if (!o.json)
    std::printf("MuJoCo %s, %s, load %s\n", mj_versionString(), machine.c_str(), loadBefore.c_str());

  for (const std::string& name : o.cases) {
    const Case c = loadCase(name, o);
    const sim::detail::RobotModel model =
        sim::detail::buildRobotModel(c.robot.body, sim::detail::PoseSource::RobogenFloat);
    for (const auto& j : model.joints) {
      if (j.rotation)
        throw Error(c.name + ": part '" + j.partId +
                    "' has a rotational motor (rotator, wheel or wheg), which this benchmark does not drive");
    }
    MjcfOptions mo = o.mjcf;
    mo.kv = o.fixedKv > 0 ? std::vector<double>(model.motorJoints.size(), o.fixedKv)
                          : servoGains(c.robot, model, c.arena, config, mo, o.kvTarget);
    MujocoRobot mj(c.robot, model, c.arena, config, mo);
    if (!o.writeMjcf.empty()) {
      const std::string file = o.cases.size() > 1 ? o.writeMjcf + "." + c.name + ".xml" : o.writeMjcf;
      std::ofstream out(file);
      out << mj.mjcf().xml;
      if (!out) throw Error("cannot write " + file);
    }

    // 1. Agreement over the first second.
    const Trajectory ta = recolabTrajectory(c, config, o.compareSeconds);
    const Trajectory tb = mujocoTrajectory(mj, config, o.compareSeconds);
    if (o.trace) {
      // Per control step of the compared time: hinge angles (rad) and core height (m), ReCoLab/MuJoCo.
      for (std::size_t i = 0; i < ta.joints.size() && i < tb.joints.size(); ++i) {
        std::printf("trace %s %zu:", c.name.c_str(), i);
        for (std::size_t j = 0; j < ta.joints[i].size(); ++j)
          std::printf(" %.3f/%.3f", ta.joints[i][j], tb.joints[i][j]);
        std::printf("  z %.4f/%.4f\n", ta.core[i].z, tb.core[i].z);
      }
    }
    const Agreement ag = compare(ta, tb);
    const double positionTolerance = kComparePositionFloor + kComparePositionShare * ag.recolabTravel;
    const bool close =
        ag.positionRms <= positionTolerance && ag.angleRmsDeg <= kCompareAngleTolerance && mj.finite();
    allClose = allClose && close;

    // 2. Timing: the same simulated time on each engine, alternating, whole control loop (brain, sensors).
    sim::Simulation rs(c.robot, c.arena, config);
    sim::EvaluateOptions eo;
    eo.seconds = o.seconds;
    std::vector<double> rRate, mRate;
    double mjIterations = 0, mjContacts = 0, recolabTravel = 0, mujocoTravel = 0;
    bool mjFinite = true;
    for (int r = 0; r < o.repeats; ++r) {
      const std::uint64_t s0 = rs.physicsSteps();
      const double c0 = cpuSeconds();
      const sim::EvaluationOutcome out = sim::runEpisode(rs, c.robot.brain, eo);
      const double c1 = cpuSeconds();
      rRate.push_back(static_cast<double>(rs.physicsSteps() - s0) / (c1 - c0));
      recolabTravel = std::hypot(out.end.x - out.start.x, out.end.y - out.start.y);

      const std::uint64_t m0 = mj.steps();
      const long long i0 = mj.solverIterations(), k0 = mj.contacts();
      const int controls = static_cast<int>(std::round(o.seconds / config.controlPeriod()));
      const double c2 = cpuSeconds();
      mj.reset();
      const Pose start = mj.corePose();
      for (int k = 0; k < controls; ++k) mj.stepControl();
      const double c3 = cpuSeconds();
      const auto steps = static_cast<double>(mj.steps() - m0);
      mRate.push_back(steps / (c3 - c2));
      mjIterations = static_cast<double>(mj.solverIterations() - i0) / steps;
      mjContacts = static_cast<double>(mj.contacts() - k0) / steps;
      const Pose end = mj.corePose();
      mujocoTravel = std::hypot(end.x - start.x, end.y - start.y);
      mjFinite = mjFinite && mj.finite();
    }
    // The share of MuJoCo's loop spent in mj_step (the rest: servo law, IMU, sensors, brain), in a separate
    // run so the timed runs above carry no extra clock reads.
    double mjStepShare = 0;
    {
      const int controls = static_cast<int>(std::round(o.seconds / config.controlPeriod()));
      mj.timeSteps(true);
      const double before = mj.stepSeconds();
      const double c0 = cpuSeconds();
      mj.reset();
      for (int k = 0; k < controls; ++k) mj.stepControl();
      mjStepShare = (mj.stepSeconds() - before) / (cpuSeconds() - c0);
      mj.timeSteps(false);
    }
    const double rMed = median(rRate), mMed = median(mRate);
    // Each repeat's two runs are adjacent in time, so their ratio sees the same machine load.
    std::vector<double> pairRatios;
    for (std::size_t i = 0; i < rRate.size(); ++i) pairRatios.push_back(rRate[i] / mRate[i]);
    const double pairRatio = median(pairRatios);
    Json jc = {{"robot", c.name},
               {"parts", body::stats(c.robot.body).parts},
               {"bodies", mj.mjcf().bodies},
               {"hinges", mj.mjcf().joints},
               {"motors", model.motorJoints.size()},
               {"contactPairs", mj.mjcf().pairs},
               {"mass", mj.mjcf().mass},
               {"kv", mo.kv},
               {"agreement",
                {{"seconds", o.compareSeconds},
                 {"corePositionRms", ag.positionRms},
                 {"corePositionMax", ag.positionMax},
                 {"coreYawRmsDeg", ag.yawRmsDeg},
                 {"hingeAngleRmsDeg", ag.angleRmsDeg},
                 {"hingeAngleMaxDeg", ag.angleMaxDeg},
                 {"recolabTravel", ag.recolabTravel},
                 {"mujocoTravel", ag.mujocoTravel},
                 {"corePositionTolerance", positionTolerance},
                 {"hingeAngleToleranceDeg", kCompareAngleTolerance},
                 {"close", close}}},
               {"recolabStepsPerSecond", rRate},
               {"mujocoStepsPerSecond", mRate},
               {"recolabMedian", rMed},
               {"mujocoMedian", mMed},
               {"ratio", rMed / mMed},
               {"pairRatios", pairRatios},
               {"pairRatioMedian", pairRatio},
               {"mujocoSolverIterationsPerStep", mjIterations},
               {"mujocoContactsPerStep", mjContacts},
               {"mujocoSolverIterationsMax", mj.maxSolverIterations()},
               {"mujocoStepShare", mjStepShare},
               {"recolabTravel", recolabTravel},
               {"mujocoTravel", mujocoTravel},
               {"mujocoFinite", mjFinite}};
    report["cases"].push_back(jc);
    if (!o.json) {
      std::printf("\n%s: %d bodies, %d hinges (%zu servos), %d explicit hinge pairs, %.4f kg\n",
                  c.name.c_str(), mj.mjcf().bodies, mj.mjcf().joints, model.motorJoints.size(),
                  mj.mjcf().pairs, mj.mjcf().mass);
      std::printf(
          "  first %.2g s: core position RMS %.2f mm (max %.2f), yaw RMS %.2f deg, hinge angle RMS %.2f deg "
          "(max %.2f); travel ReCoLab %.1f mm, MuJoCo %.1f mm; tolerance %.1f mm, %.0f deg: %s\n",
          o.compareSeconds, ag.positionRms * 1e3, ag.positionMax * 1e3, ag.yawRmsDeg, ag.angleRmsDeg,
          ag.angleMaxDeg, ag.recolabTravel * 1e3, ag.mujocoTravel * 1e3, positionTolerance * 1e3,
          kCompareAngleTolerance, close ? "close" : "FAR OFF");
      std::printf(
          "  %g s x %d, alternating: ReCoLab (robot engine) %.0f steps/s, MuJoCo (Newton) %.0f steps/s, "
          "ratio %.2f (median of the %d paired ratios %.2f)\n",
          o.seconds, o.repeats, rMed, mMed, rMed / mMed, o.repeats, pairRatio);
      std::printf(
          "  MuJoCo: %.2f solver iterations (at most %d) and %.2f contacts per step, %.0f %% of its loop in "
          "mj_step; %g s travel ReCoLab %.3f m, MuJoCo %.3f m%s\n",
          mjIterations, mj.maxSolverIterations(), mjContacts, 100 * mjStepShare, o.seconds, recolabTravel,
          mujocoTravel, mjFinite ? "" : " (NOT FINITE)");
    }
  }
  report["loadAfter"] = loadAverage();
  report["close"] = allClose;
  if (o.json)
    std::cout << report.dump(2) << "\n";
  else
    std::printf("\nload after %s\n", loadAverage().c_str());
  return allClose ? 0 : 1;
}

}  // namespace
}  // namespace recolab::bench

int main(int argc, char** argv) {
  try {
    return recolab::bench::run(recolab::bench::parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "recolab-bench-mujoco: " << e.what() << "\n";
    return 2;
  }
}
