// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The immutable half of a simulation, as MuJoCo's mjModel is to mjData: everything about one robot
/// in one arena under one SimConfig that no step changes. Built once per robot and shared, as
/// std::shared_ptr<const Model>, by every Simulation (the per-episode state, simulation.hpp) that runs it:
/// the trials of an evaluation, the episodes of lifetime learning, simulations on other threads.
///
/// It holds the robot's physics model (rigid bodies of welded links, their boxes, masses and inertias, the
/// hinges, sensor and link frames), the arena (a copy) and its walls and obstacles as boxes, the robot's
/// start frame in the world, the SimConfig and what follows from them (time step, servo impulse limits, the
/// IMU's inputs, each motor's kind, the engine's parameters). The definition lives in core/src/sim
/// (model_impl.hpp), so no Bullet type appears here.
///
/// Thread safety: a Model never changes after construction; any number of threads may read one and run
/// Simulations over it at once.

#include <memory>

#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::sim {

class Simulation;

class Model {
 public:
  /// Builds the model of `robot` in `arena`, started at `start` (nullptr: the arena's start). Throws Error
  /// if the config is unusable (time step, rates, iteration counts) or the robot cannot be simulated (e.g.
  /// empty, NaN parameters). Share it with std::make_shared<const Model>(…).
  Model(const robot::Robot& robot, const arena::Arena& arena, const SimConfig& config,
        const arena::Pose2* start = nullptr);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  const SimConfig& config() const;
  const arena::Arena& arena() const;
  /// Where the robot starts: the pose given at construction, or the arena's start.
  const arena::Pose2& start() const;
  /// The body's model (Recolab3 or Robogen), which chooses the contact and sensor models.
  body::BodyModel bodyModel() const;

  /// Sensor values the brain reads (IoLayout order): 6 IMU values (none for a CoreComponentNoIMU), then one
  /// per sensor part.
  int inputCount() const;
  /// Motor outputs the brain drives (IoLayout order).
  int motorCount() const;
  /// Rigid bodies after welding every rigidly connected link together (1 + number of hinges).
  int bodyCount() const;
  /// Links of every part (Simulation::linkPoses gives one pose per link).
  int linkCount() const;
  /// Total mass, kg.
  double mass() const;

 private:
  friend class Simulation;
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace recolab::sim
