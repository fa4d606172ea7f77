// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One robot in MuJoCo with ReCoLab's control loop around it (mujoco_robot.cpp): the MJCF of its physics
// model compiled, driven by its brain at ReCoLab's actuation rate, with the servo law, the IMU and the IR
// and light sensors emulated from MuJoCo's body state as sim::Simulation computes them; and the actuator
// gains that hold a servo's stiffness (servoGains). main.cpp compares it with ReCoLab's engine and times
// both.

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "mjcf.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/brain/network.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"
#include "sim/raycast.hpp"
#include "sim/robot_model.hpp"

namespace recolab::bench {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// CPU time of the calling thread, s.
double cpuSeconds();

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

struct Pose {
  double x = 0, y = 0, z = 0, yaw = 0;
};

// One robot in MuJoCo with ReCoLab's control loop around it (sim::Simulation and sim::runEpisode).
class MujocoRobot {
 public:
  MujocoRobot(const robot::Robot& robot, const sim::detail::RobotModel& model, const arena::Arena& arena,
              const sim::SimConfig& config, const MjcfOptions& options);

  const mjModel& model() const { return *m_; }
  mjData& data() { return *d_; }
  const Mjcf& mjcf() const { return mjcf_; }

  // The episode's start (Simulation::reset and runEpisode's first lines): rest pose, servos at zero, the
  // hold steps, the brain's clock at 0.
  void reset();

  // One control period: sense, think, act, then the physics steps.
  void stepControl();

  double time() const { return static_cast<double>(steps_) * config_.timeStep; }
  std::uint64_t steps() const { return totalSteps_; }
  long long solverIterations() const { return solverIterations_; }
  long long contacts() const { return contacts_; }
  int maxSolverIterations() const { return maxSolverIterations_; }
  /// Measure CPU time inside mj_step from now on (costs two clock reads a step).
  void timeSteps(bool on) { timeSteps_ = on; }
  double stepSeconds() const { return stepSeconds_; }

  Pose corePose() const;
  std::vector<double> jointAngles() const;
  bool finite() const;

 private:
  void stepPhysics();
  Isometry3d coreFrame() const;
  void trackImu();
  Isometry3d geomPose(int g) const;
  double robotHit(const Vector3d& o, const Vector3d& dir, double range, int skipPart) const;
  void readSensors();
  Isometry3d bodyPose(int modelBody) const;
  double readIr(const Isometry3d& frame, int part) const;
  double readLight(const Isometry3d& frame, int part) const;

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
                               double target);

}  // namespace recolab::bench
