// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Model::Impl: what a sim::Model holds (recolab/sim/model.hpp), in the simulator's own types. Built once by
// Model's constructor (model.cpp) and never changed after, so every Simulation over the model reads it
// without locks; the engines keep references into it (the robot model, the arena's boxes) for as long as
// their Simulation holds the model.
//
// Internal to the simulator: Bullet's LinearMath types are used for the geometry; none leaves core/src/sim.

#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "bullet_engine.hpp"
#include "raycast.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/sim/config.hpp"
#include "recolab/sim/model.hpp"
#include "robot_engine.hpp"
#include "robot_model.hpp"

namespace recolab::sim {

struct Model::Impl {
  SimConfig config;
  detail::RobotModel robot;  // bodies, hinges, sensor and link frames
  arena::Arena arena;
  arena::Pose2 start;
  body::BodyModel bodyModel = body::BodyModel::Robogen;
  Eigen::Isometry3d startFrame = Eigen::Isometry3d::Identity();  // robot frame in the world at the start
  // The arena's walls and obstacles as boxes, for the engine and the ray casts (the floor is the plane
  // z = 0).
  std::vector<detail::RayBox> staticBoxes;
  // RoboGen's sensor models (Robogen bodies): the IMU by finite differences of the core's pose, an ambient
  // light of 0.04, IR rays that hit the robot's own parts too.
  bool robogenSensors = false;

  // Derived constants.
  double dt = 0.005;                // s
  double rangeRad = 0.0;            // a servo's range either side of its centre
  btScalar maxImpulse = 0;          // a servo's, per step
  btScalar rotationImpulse = 0;     // a rotational motor's, per step
  std::size_t imuInputs = 0;        // 6, or 0 for a CoreComponentNoIMU
  std::vector<char> motorRotation;  // per motor: rotational (velocity-driven), not a servo
  // Bullet forms of the model's frames (converted once, not every step).
  btTransform coreInBody = btTransform::getIdentity();
  std::vector<btTransform> linkInBody;
  // The engine's settings (SimConfig::engine says which of the two is used).
  detail::EngineParams robotEngine;
  detail::BulletParams bulletEngine;

  btScalar jointImpulse(std::size_t joint) const {
    return robot.joints[joint].rotation ? rotationImpulse : maxImpulse;
  }
  std::size_t inputCount() const { return imuInputs + robot.sensors.size(); }
};

}  // namespace recolab::sim
