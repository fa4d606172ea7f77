// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// MJCF (MuJoCo's XML model format) for one of ReCoLab's robots in its arena, written from the simulator's
// own physics model (sim::detail::RobotModel): the same rigid bodies, boxes, masses, principal inertias and
// hinges, the arena's floor, walls and obstacles. Pure C++ (no MuJoCo): the generator is tested without it.
//
// Mapping (the robot frame placed as sim::Simulation places it, joints at zero):
// - model body i is an MJCF body whose frame is the model body's frame (centre of mass, principal axes), with
//   an <inertial> of its mass and principal moments; body 0 (the core's) has a free joint, every other body
//   hangs from the parent side of its hinge;
// - a hinge is a hinge joint at the pivot about −z of the model's joint frame, so that MuJoCo's joint angle
//   and velocity are ReCoLab's (Bullet's hinge-angle convention);
// - a servo is a velocity actuator on its joint, force limited to the servo torque; its gain kv is per joint
//   (MjcfOptions::kv, chosen by the caller);
// - boxes are box geoms. Robot boxes collide as ReCoLab's own engine (recolab) lets them for Robogen bodies
//   (RoboGen's rule): with the floor and the arena's boxes, and with boxes of any other part on another
//   body. MuJoCo's own filter (contype/conaffinity, never within a body, never a parent with its child) does
//   that for every pair of bodies not hinged together; a hinge's two bodies get explicit <pair>s for their
//   boxes of different parts, only those that can meet at some hinge angle (their bounding spheres, turned
//   about the hinge axis, come within reach). With SimConfig::selfCollision off robot boxes meet only the
//   arena;
// - sites: "core" at the core part's frame (the IMU), "sensorN" at sensor N's frame (+x looks).

#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/sim/config.hpp"
#include "sim/robot_model.hpp"

namespace recolab::bench {

struct MjcfOptions {
  /// Velocity gain of each motor's actuator (IoLayout order), N·m·s/rad; empty: 1e-3 for every motor.
  std::vector<double> kv;
  double armature = 0.0;             ///< added rotor inertia of every servo's hinge, kg·m²
  int iterations = 100;              ///< Newton iterations at most (MuJoCo 2.2's default)
  double tolerance = 1e-8;           ///< solver tolerance (MuJoCo 2.2's default)
  std::string integrator = "Euler";  ///< "Euler" (MuJoCo's default) or "implicit"
  /// Contact softness: solref (time constant s, damping ratio) and solimp (MuJoCo's defaults unless set).
  double solrefTime = 0.02, solrefDamping = 1.0;
  double solimp[3] = {0.9, 0.95, 0.001};
  /// The explicit pairs of a hinge's two bodies (false: MuJoCo's filter alone, which never lets them meet;
  /// for measuring what the pairs cost).
  bool hingePairs = true;
  int nconmax = 200;  ///< contact buffer (a huge one makes mj_resetData slow)
  int njmax = 1000;   ///< constraint-row buffer
};

struct Mjcf {
  std::string xml;
  /// For every robot geom in document order: the assembly index of the part it belongs to. Robot geoms are
  /// named "g0", "g1", ...; arena geoms "floor", "wallN", "obstacleN".
  std::vector<int> geomPart;
  int bodies = 0;     ///< robot bodies
  int joints = 0;     ///< hinges
  int pairs = 0;      ///< explicit contact pairs (boxes of a hinge's two bodies that can meet)
  double mass = 0.0;  ///< sum of the <inertial> masses, kg
};

/// The MJCF of `model` placed at `start` (the robot frame in the world, as sim::Simulation computes it) in
/// `arena` with `config`'s time step, gravity and servo. Throws Error if `options.kv` has the wrong size.
Mjcf writeMjcf(const sim::detail::RobotModel& model, const Eigen::Isometry3d& start,
               const arena::Arena& arena, const sim::SimConfig& config, const MjcfOptions& options);

/// The robot frame in the world at the start, as sim::Simulation places it: at the arena's start pose,
/// lifted so the lowest box is config.startHeight above the floor.
Eigen::Isometry3d startFrame(const sim::detail::RobotModel& model, const arena::Arena& arena,
                             const sim::SimConfig& config);

}  // namespace recolab::bench
