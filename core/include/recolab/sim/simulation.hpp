// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The simulator (Bullet and ReCoLab's own engine, hidden behind this interface), split as MuJoCo's
/// mjModel and mjData: a Model (model.hpp) is what does not change during an episode (the robot's bodies,
/// hinges and sensor frames, the arena's boxes, the start frame, the SimConfig and the constants that follow
/// from them), built once per robot and shared as std::shared_ptr<const Model>; a Simulation is one episode's
/// state over a model (its own physics engine, servo targets, sensor readings, noise stream, step count and
/// validity). reset() restores the start state cheaply, so lifetime learning runs thousands of episodes on
/// one Simulation without rebuilding anything, and further Simulations of the same robot (on other threads,
/// say) reuse its Model instead of building it again.
///
/// Thread safety: one Simulation per thread; different Simulation objects never share mutable state, and any
/// number of them, on any threads, may share one Model.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"
#include "recolab/sim/model.hpp"

namespace recolab::sim {

/// Revision of the simulated physics: raised whenever a change alters trajectories (not just speed), so a
/// run database can tell that it was computed by another simulator. 1: ReCoLab 0.1's first simulator (floor
/// as a static box, Bullet's compound contacts and scalar solver rows); 2: floor plane with box-corner
/// contacts and SSE solver rows (docs/performance-sim.md, "Third round"); 3: ReCoLab's own engine by default
/// (SimConfig::engine, docs/performance-sim.md, "Fourth round"; revision 2 is still engine "bullet");
/// 4: robots built as RoboGen builds them (body::BodyModel::Robogen), hinge rows converged
/// (SimConfig::jointIterations), RoboGen's 2 mm start drop (docs/fidelity.md). Revision 3 is still what
/// a Recolab3 body with one hinge pass and no drop computes, so revision-3 runs resume unchanged; 5: the
/// recolab engine solves the hinges directly (SimConfig::jointSolver) and finds contact points anew every
/// step as ODE does (SimConfig::contactPoints), and the gyroscope's turn angle comes from atan2
/// (SimConfig::acosTurnRate); revision 4 is still what swept hinges, persistent points and the acos turn
/// angle compute; 6: the recolab engine solves the servo, contact and friction rows on the articulated robot
/// (SimConfig::jointSolver "articulated"); revision 5 is still what the "direct" joint solver computes; 7:
/// the bullet engine has RoboGen's contact model for Robogen bodies (SimConfig::bulletContacts); revision 6
/// is still what "bullet" contacts compute, and the recolab engine computes revision 6 bit for bit; 8: the
/// recolab engine bounds friction as ODE does for RoboGen (SimConfig::frictionBounds "ode"); revision 7 is
/// still what "coupled" bounds compute, and the bullet engine computes revision 7 bit for bit; 9: both
/// engines place a Robogen body's parts where RoboGen's single-precision build puts them
/// (SimConfig::partPlacement "robogen"); revision 8 is still what "exact" placement computes; 10: the bullet
/// engine solves each step's rows exactly, as ODE does for RoboGen (SimConfig::bulletSolver "dantzig");
/// revision 9 is still what "sequential" computes, and the recolab engine computes revision 9 bit for bit;
/// 11: the recolab engine couples the articulated rows through the hinge factor's forward solve and solves
/// their symmetric systems as such (SimConfig::rowCouplings "schur"); revision 10 is still what "responses"
/// computes, and the bullet engine computes revision 10 bit for bit.
inline constexpr int kPhysicsRevision = 11;

/// The core's pose in the world, m and rad.
struct CorePose {
  double x = 0.0, y = 0.0, z = 0.0;
  double yaw = 0.0;
};

/// One control step of a recorded evaluation.
struct Sample {
  double t = 0.0;  ///< s
  CorePose core;
  std::vector<double> inputs;   ///< sensor vector (IoLayout order)
  std::vector<double> outputs;  ///< motor outputs in [0,1]
  std::vector<double> joints;   ///< motor hinge angles after the step, rad (IoLayout order)
};

/// Per-part world poses at one control step (for 3D replay): one entry per link of every part, in
/// assembly order (part index, link index).
struct LinkPose {
  float px, py, pz;      ///< m
  float qw, qx, qy, qz;  ///< unit quaternion
};

/// The pose a fraction `alpha` ∈ [0, 1] of the way from `a` to `b`: position linearly, orientation along
/// the shorter great arc (slerp). Replay uses it to show smooth motion between recorded control steps.
LinkPose interpolate(const LinkPose& a, const LinkPose& b, double alpha);

/// Where each part's root body sits in the world (RoboGen's Model::getRootPosition: the first box of the
/// part's first link, i.e. the core or brick centre or the parent-side slot plate), one per part of
/// `assembly` in assembly order, from the link poses of a Simulation of that body (Simulation::linkPoses).
std::vector<Eigen::Vector3d> partRoots(const body::Assembly& assembly, const std::vector<LinkPose>& links);

/// RoboGen's racing fitness (scenario/RacingScenario.cpp): the smallest horizontal (x-y) distance of any
/// part root (partRoots) from the start position, m.
double racingDistance(const std::vector<Eigen::Vector3d>& roots, const CorePose& start);

class Simulation {
 public:
  /// A new episode state over `model` (shared, not copied), at the start state of reset(1): builds this
  /// Simulation's physics engine from the model. Throws Error if `model` is null.
  explicit Simulation(std::shared_ptr<const Model> model);
  /// Builds a Model of its own (see Model's constructor, which throws Error if the robot cannot be built,
  /// e.g. empty, NaN parameters) and a Simulation over it: for one-shot simulations.
  Simulation(const robot::Robot& robot, const arena::Arena& arena, const SimConfig& config,
             const arena::Pose2* start = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Restores the start state; `seed` seeds the noise stream. No allocation of Bullet objects.
  void reset(std::uint64_t seed);

  /// The model this state runs (the one given at construction, never a copy).
  const Model& model() const;
  /// The model's (Model::inputCount, motorCount, bodyCount, config).
  int inputCount() const;
  int motorCount() const;
  /// Rigid bodies after welding every rigidly connected link together (1 + number of hinges).
  int bodyCount() const;
  const SimConfig& config() const;

  /// Sensor readings of the current step (IoLayout order): 6 IMU values then one per sensor part. They are
  /// computed when first read after a step (the accelerometer from the last two steps' velocities), so
  /// steps between control updates do not pay for them.
  /// - IMU: specific force (acceleration minus gravity, m/s²; +9.81 along the core's up axis at rest) and
  ///   angular velocity (rad/s), both in the core's frame; for Robogen bodies as RoboGen computes them, by
  ///   finite differences of the core's position and attitude every physics step.
  /// - IR: 1 − d/0.255 for the nearest surface at distance d (m) along the sensor's +x, 0 when none is
  ///   within 0.255 m: the arena (floor, wall, obstacle) and, for Robogen bodies, the robot's other parts.
  /// - Light: RoboGen's ambient 0.04 (Robogen bodies) plus Σ over lights of intensity · 1/(1+exp(0.2653·deg
  /// − 4.806)) · min(1, 0.15634/d²), for lights
  ///   less than 42° off the sensor's +x axis with nothing (arena or another part) in between; clamped to
  ///   [0, 1]. 42° is RoboGen's actual cutoff (its 15° HALF_APERTURE constant is unused by its code).
  /// - Noise: Gaussian with sigma config().noise.sensorSigma added to every value each time the readings
  ///   are computed (seeded by reset()).
  std::span<const double> sensors() const;
  /// Sets servo targets from network outputs in [0,1] (size motorCount()).
  void setMotorTargets(std::span<const double> outputs);

  /// Advances one control period (config().stepsPerControl() physics steps). Returns false if the
  /// simulation diverged; then invalidReason() says why and the state must not be stepped further.
  bool stepControl();
  /// Advances a single physics step.
  bool stepPhysics();

  double time() const;
  CorePose corePose() const;
  bool valid() const;
  const std::string& invalidReason() const;

  /// Current angle of each active hinge (rad), in motor order.
  std::vector<double> jointAngles() const;
  /// World poses of every link (see LinkPose), appended to `out`.
  void linkPoses(std::vector<LinkPose>& out) const;
  /// Physics steps since construction (for benchmarks).
  std::uint64_t physicsSteps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What an evaluation produces (beyond what a fitness function computes).
struct Recording {
  std::vector<Sample> samples;                ///< one per control step, if recorded
  std::vector<std::vector<LinkPose>> frames;  ///< one per control step, if recordFrames
};

/// Observer of an evaluation, called once per control step after the physics advanced.
/// (Called per control step, not per body: virtual dispatch here is off the hot path.)
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void begin(const Simulation& sim) {}
  /// Return false to stop the evaluation early (e.g. goal reached).
  virtual bool observe(const Simulation& sim) = 0;
};

struct EvaluateOptions {
  double seconds = -1.0;  ///< < 0: config().seconds
  bool recordSamples = false;
  bool recordFrames = false;
  std::uint64_t seed = 1;
};

struct EvaluationOutcome {
  bool valid = true;
  std::string invalidReason;
  CorePose start, end;
  double seconds = 0.0;  ///< simulated time
  Recording recording;
};

/// Runs the robot's brain in `sim` from reset for the given time, calling `observer` each control step.
EvaluationOutcome runEpisode(Simulation& sim, const brain::BrainGenome& brain, const EvaluateOptions& options,
                             StepObserver* observer = nullptr);

}  // namespace recolab::sim
