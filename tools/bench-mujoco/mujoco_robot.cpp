// SPDX-License-Identifier: GPL-3.0-or-later
// MujocoRobot (mujoco_robot.hpp): the MJCF compiled in memory, ReCoLab's control loop (the servo law, the
// IMU's finite differences, the IR and light sensors by ray casts against MuJoCo's geoms), and the actuator
// gains from the mass matrix at the start pose.

#include "mujoco_robot.hpp"

#include <time.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "recolab/body/body.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"

namespace recolab::bench {
namespace {

// Sensor constants of sim::Simulation (simulation.cpp).
constexpr double kIrRange = 0.255;
constexpr double kRobogenAmbientLight = 0.04;
constexpr double kLightSlope = 0.26530016;
constexpr double kLightOffset = 4.80599073;
constexpr double kLightDistanceScale = 0.15634027;
constexpr double kLightCutoffDeg = 42.0;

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

}  // namespace

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

MujocoRobot::MujocoRobot(const robot::Robot& robot, const sim::detail::RobotModel& model,
                         const arena::Arena& arena, const sim::SimConfig& config, const MjcfOptions& options)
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

void MujocoRobot::reset() {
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

void MujocoRobot::stepControl() {
  readSensors();
  net_.step(sensors_, time(), outputs_);
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    targets_[i] = (std::clamp(outputs_[i], 0.0, 1.0) * 2.0 - 1.0) * rangeRad_;
  for (int i = 0; i < stepsPerControl_; ++i) stepPhysics();
}

Pose MujocoRobot::corePose() const {
  const Isometry3d c = coreFrame();
  return {c.translation().x(), c.translation().y(), c.translation().z(),
          std::atan2(c.linear()(1, 0), c.linear()(0, 0))};
}

std::vector<double> MujocoRobot::jointAngles() const {
  std::vector<double> a;
  for (int q : motorQpos_) a.push_back(d_->qpos[q]);
  return a;
}

bool MujocoRobot::finite() const {
  for (int i = 0; i < m_->nq; ++i) {
    if (!std::isfinite(d_->qpos[i])) return false;
  }
  return true;
}

// The servo law of sim::Simulation::stepPhysics, then one MuJoCo step and the IMU's finite differences.
void MujocoRobot::stepPhysics() {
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
Isometry3d MujocoRobot::coreFrame() const {
  Isometry3d body = Isometry3d::Identity();
  body.translation() = Vector3d(d_->qpos[0], d_->qpos[1], d_->qpos[2]);
  body.linear() =
      Quaterniond(d_->qpos[3], d_->qpos[4], d_->qpos[5], d_->qpos[6]).normalized().toRotationMatrix();
  return body * model_.core.inBody;
}

// sim::Simulation's trackImu: finite differences of the core's position and attitude every step.
void MujocoRobot::trackImu() {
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

Isometry3d MujocoRobot::geomPose(int g) const {
  Isometry3d t = Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    t.translation()[i] = d_->geom_xpos[3 * g + i];
    for (int k = 0; k < 3; ++k) t.linear()(i, k) = d_->geom_xmat[9 * g + 3 * i + k];
  }
  return t;
}

double MujocoRobot::robotHit(const Vector3d& o, const Vector3d& dir, double range, int skipPart) const {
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
void MujocoRobot::readSensors() {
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

Isometry3d MujocoRobot::bodyPose(int modelBody) const {
  const int b = modelBody + 1;  // MuJoCo body 0 is the world; robot bodies follow in model order
  Isometry3d t = Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    t.translation()[i] = d_->xpos[3 * b + i];
    for (int k = 0; k < 3; ++k) t.linear()(i, k) = d_->xmat[9 * b + 3 * i + k];
  }
  return t;
}

double MujocoRobot::readIr(const Isometry3d& frame, int part) const {
  const Vector3d o = frame.translation(), dir = frame.linear().col(0);
  double best = sim::detail::rayFloor(o, dir, kIrRange);
  for (const auto& b : staticBoxes_) best = std::min(best, sim::detail::rayBox(o, dir, kIrRange, b));
  best = std::min(best, robotHit(o, dir, kIrRange, part));
  return best <= kIrRange ? 1.0 - best / kIrRange : 0.0;
}

double MujocoRobot::readLight(const Isometry3d& frame, int part) const {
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

}  // namespace recolab::bench
