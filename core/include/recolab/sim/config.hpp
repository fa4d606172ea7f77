// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Simulation settings (SPEC §3, §9). Defaults are RoboGen's.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "recolab/common/json.hpp"
#include "recolab/common/range.hpp"
#include "recolab/common/words.hpp"

namespace recolab::sim {

/// Hobby-servo model: proportional velocity control v = −gain·(angle − target)/dt, clamped.
struct ServoConfig {
  double maxVelocity = 5.235987755982989;  ///< rad/s (RoboGen: 50 rpm)
  double maxTorque = 0.176580;             ///< N·m (RoboGen: 1.8 kg·cm)
  double proportionalGain = 0.5;
  double rangeDeg = 45.0;  ///< network output [0,1] maps to [−range, +range], degrees
  bool operator==(const ServoConfig&) const = default;
};

/// The reality gap: Gaussian sensor noise (sigma, in sensor units) and uniform motor noise proportional to
/// the signal (fraction). Drawn from the evaluation's seeded stream.
struct NoiseConfig {
  double sensorSigma = 0.0;
  double motorFraction = 0.0;
  bool operator==(const NoiseConfig&) const = default;
};

/// The rigid-body engine behind a simulation. Both simulate the same physics model (docs/performance-sim.md):
/// `Recolab` ("recolab"; "robot" before ReCoLab 0.9.0) is ReCoLab's own engine written for one robot in a box
/// arena (the default, about twice as fast); `Bullet` runs the same robot in Bullet's
/// btDiscreteDynamicsWorld, the reference it is tested against.
enum class Engine { Recolab, Bullet };

/// How the `recolab` engine solves the hinges (docs/fidelity.md). `Articulated`: the hinges' pivot and axis
/// rows exactly (a sparse factorisation of their coupled system once per step), and the servo, contact and
/// friction rows by Gauss-Seidel on their coupling through the articulated robot, so that every update
/// holds the hinges exactly, as ODE's exact solver does for RoboGen. `Direct`: the hinges exactly in each
/// iteration and the servos on the articulated robot, contacts and friction on the free bodies (physics
/// revision 5). `Sweeps`: `jointIterations` Gauss-Seidel passes over the hinge rows per iteration (physics
/// revision 4). The `bullet` engine sweeps.
enum class JointSolver { Direct, Sweeps, Articulated };

/// How the `recolab` engine finds a Robogen body's contact points. `Fresh`: anew every step, penetrating
/// points only, as ODE's collision tests give them to RoboGen. `Persistent`: kept from step to step in
/// Bullet-style manifolds within a breaking threshold (physics revision 4). The `bullet` engine finds them
/// anew with RoboGen's contacts (BulletContacts::Robogen) and keeps Bullet's manifolds otherwise; Recolab3
/// bodies always use persistent points.
enum class ContactPoints { Fresh, Persistent };

/// The `bullet` engine's contact model for Robogen bodies (docs/fidelity.md). `Robogen`: RoboGen's soft
/// contacts (ODE's soft ERP 0.96 and CFM 0.01 on every contact point, force-dependent slip 0.01 as CFM on
/// the friction rows, no split impulse), its friction pyramid on the contact's fixed tangent basis, its
/// joint error reduction 0.1, and its self-collision rule (hinged bodies collide too), as the `recolab`
/// engine has them. `Bullet`: Bullet's own (rigid contacts with split impulse, friction along the sliding
/// direction, Bullet's joint error reduction 0.2, hinged bodies never collide), as runs stored with physics
/// revision 6 or earlier used on the `bullet` engine. The `recolab` engine and Recolab3 bodies ignore it.
enum class BulletContacts { Robogen, Bullet };

/// The `bullet` engine's constraint solver with RoboGen's contact model (docs/fidelity.md, revision 10).
/// `Dantzig`: every step's joint, contact and friction rows solved exactly as one LCP by Dantzig's
/// pivoting, each friction row bounded by μ times its contact's normal impulse, as ODE solves RoboGen's
/// steps (Bullet's MLCP solver; the rare steps it cannot solve fall back to `Sequential`). `Sequential`:
/// Bullet's sequential impulses, `solverIterations` Gauss-Seidel iterations with `jointIterations` hinge
/// passes each, as runs stored with physics revision 9 or earlier used. Bullet's own contacts
/// (BulletContacts::Bullet), Recolab3 bodies and the `recolab` engine ignore it.
enum class BulletSolver { Dantzig, Sequential };

/// How the `recolab` engine bounds a Robogen body's friction rows (docs/fidelity.md, revision 8). `Ode`: as
/// ODE's Dantzig solver does for RoboGen, every friction row is bounded by μ times its contact's normal
/// impulse as solved with every friction impulse zero (the servos and normals are solved first; then all
/// rows, with those bounds fixed). `Coupled`: the bounds follow the contact's current normal impulse, the
/// Coulomb cone of the final solution (physics revisions 6 and 7, which runs stored with them resume with).
/// The `bullet` engine, and the `recolab` engine's other joint solvers, ignore it.
enum class FrictionBounds { Ode, Coupled };

/// How the `recolab` engine's articulated solver works out the couplings of a Robogen body's servo, contact
/// and friction rows through the hinges, and solves their LCP (docs/fidelity.md, revision 11). `Schur`: the
/// Schur complement S = D − YᵀY from the forward solve Y = L⁻¹B of the rows' couplings B to the hinges
/// through the hinges' factor L, and the free rows' symmetric systems by elimination on one triangle.
/// `Responses`: every row's velocity response on every body, S from those, and every free-row system by
/// Gaussian elimination with partial pivoting (physics revisions 6 to 10). The same LCP, rounded
/// differently; `Schur` takes about a tenth less time a step. The `bullet` engine, and the `recolab`
/// engine's other joint solvers, ignore it.
enum class RowCouplings { Schur, Responses };

/// Where a Robogen body's parts are at t = 0 (docs/fidelity.md, revision 9). `Robogen`: where RoboGen's own
/// build puts them, which works in single precision at up to 200 n m and leaves parts up to 0.25 mm and
/// 1e-5 rad off the exact layout (body::robogenBuildPoses, emulated to the last bit; the order of the parts
/// in the RoboGen file read, else ReCoLab's export order). `Exact`: the exact layout, as runs stored with
/// physics revision 8 or earlier were built. `RobogenCapped`: RoboGen's build where every part is within
/// 1 mm of the exact layout, else the exact layout, as revision 9 built them (RoboGen's build puts the ends
/// of long hinge chains of robots with 28 or more parts up to 3 mm off; from revision 10 `Robogen` follows
/// it there too). Bodies RoboGen's build is not emulated for (the rotational parts, Recolab3 bodies) always
/// get the exact layout. Both engines use it.
enum class PartPlacement { Robogen, Exact, RobogenCapped };

/// What an IR sensor reads when its ray meets several things within its 0.255 m range (docs/fidelity.md,
/// "What still differs"). `Nearest`: the nearest of them (the floor, the arena's boxes and, for Robogen
/// bodies, the robot's other parts), every revision so far. `Robogen`: what RoboGen's sensor keeps. It takes
/// the last contact ODE reports for the ray (model/sensors/IrSensor.cpp), and ODE's hash space reports the
/// geoms that did not move last, so the floor wins if the ray reaches it, else an arena box (the walls, then
/// the obstacles in the arena's order: the first listed wins), else the nearest of the robot's boxes; a ray
/// that starts inside a box meets it where it leaves (ODE's dCollideRayBox). Among the robot's own boxes
/// RoboGen keeps the one whose ODE body was stepped first, which is not emulated. Both engines use it.
enum class IrHits { Nearest, Robogen };

struct SimConfig {
  Engine engine = Engine::Recolab;
  double timeStep = 0.005;    ///< physics step, s
  double actuationHz = 25.0;  ///< brain and servo-target update rate, Hz (every 8 steps by default)
  double seconds = 8.0;       ///< evaluation length, s
  double gravity = 9.81;      ///< m/s²
  /// Solver iterations per step. With the articulated joint solver (physics revision 6), the most
  /// Gauss-Seidel sweeps a step makes where its pivoting does not settle: at 20, 8 s displacements of
  /// RoboGen's moving robots correlate with RoboGen's at Spearman 0.936 (10: 0.913; docs/fidelity.md). With
  /// the bullet engine's Dantzig solver (BulletSolver::Dantzig), the iterations of the few steps it hands to
  /// sequential impulses. Runs stored with physics revision 3 or earlier used 10.
  int solverIterations = 20;
  /// Passes over the hinge rows within each iteration when the hinges are swept (JointSolver::Sweeps, and
  /// always on the `bullet` engine). 5 converges the servos to RoboGen's exact solver
  /// (within about 1 degree RMS on its walking starfish; 1, Bullet's order, leaves the hips 20-25 degrees
  /// behind: docs/fidelity.md). Runs stored with physics revision 3 or earlier used 1.
  int jointIterations = 5;
  /// See JointSolver; runs stored with physics revision 5 used Direct, revision 4 or earlier Sweeps.
  JointSolver jointSolver = JointSolver::Articulated;
  /// See ContactPoints; runs stored with physics revision 4 or earlier used Persistent.
  ContactPoints contactPoints = ContactPoints::Fresh;
  /// See BulletContacts; runs stored with physics revision 6 or earlier used Bullet.
  BulletContacts bulletContacts = BulletContacts::Robogen;
  /// See BulletSolver; runs stored with physics revision 9 or earlier used Sequential.
  BulletSolver bulletSolver = BulletSolver::Dantzig;
  /// See FrictionBounds; runs stored with physics revision 7 or earlier used Coupled.
  FrictionBounds frictionBounds = FrictionBounds::Ode;
  /// See RowCouplings; runs stored with physics revision 10 or earlier used Responses.
  RowCouplings rowCouplings = RowCouplings::Schur;
  /// See PartPlacement; runs stored with physics revision 8 or earlier used Exact, revision 9 RobogenCapped.
  PartPlacement partPlacement = PartPlacement::Robogen;
  /// See IrHits; every physics revision so far reads Nearest.
  IrHits irHits = IrHits::Nearest;
  /// Robogen bodies' gyroscope (RoboGen differentiates the core's attitude): false takes the turn's angle
  /// from atan2; true from acos of the turn quaternion's w in single precision, as runs stored with physics
  /// revision 4 or earlier did, which reads any turn below about 0.14 rad/s as 0 or 0.14 rad/s.
  bool acosTurnRate = false;
  /// The robot's parts collide with each other (RoboGen's rule: any two parts unless on one rigid body;
  /// Recolab3 bodies: bodies not hinged together). false: parts touch only the floor and the arena.
  bool selfCollision = true;
  /// Gap between the robot's lowest point and the floor at the start, m: RoboGen drops its robots from
  /// 2 mm (scenario/Scenario.cpp); 0 starts them resting on the floor. Runs stored with physics revision 3
  /// or earlier used 0.
  double startHeight = 0.002;
  /// Physics steps before the brain first acts, the servos holding their zero position: RoboGen steps the
  /// world once before it first reads the sensors (src/Simulator.cpp). The brain's clock starts after them.
  /// Runs stored with physics revision 3 or earlier used 0.
  int holdSteps = 1;
  /// Divergence guards: any body faster than these, or a part further than `maxSeparation` (m) from its
  /// joint partner, ends the evaluation as invalid.
  double maxLinearVelocity = 20.0;    ///< m/s
  double maxAngularVelocity = 200.0;  ///< rad/s
  double maxSeparation = 0.02;        ///< m
  ServoConfig servo;
  NoiseConfig noise;
  bool operator==(const SimConfig&) const = default;

  /// Physics steps per control step (round(1 / (actuationHz · timeStep)), at least 1).
  int stepsPerControl() const;
  /// Seconds between brain updates: stepsPerControl() physics steps of timeStep (the one place it is worked
  /// out; an evaluation's fitness, the learner and the Arduino sketch all use it).
  double controlPeriod() const { return stepsPerControl() * timeStep; }
  /// Control steps in an evaluation of `seconds`.
  int controlSteps() const;
};

/// Meaningful ranges of the time fields (docs/formats.md): a physics step of 10 µs to 0.1 s, brain updates
/// at 0.1 Hz to 1 kHz, evaluations of up to an hour.
inline constexpr double kMinTimeStep = 1e-5, kMaxTimeStep = 0.1;
inline constexpr double kMinActuationHz = 0.1, kMaxActuationHz = 1000.0;
inline constexpr double kMaxSeconds = 3600.0;

/// The range of every number of the "sim" object, stated once: simConfigFromJson() checks them and the
/// experiment's parameter table (evolution/parameters.hpp), whence the workbench's hints and
/// docs/parameters.md, states them.
namespace ranges {
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();
inline constexpr ValueRange kSeconds{0.0, kMaxSeconds, true};
inline constexpr ValueRange kTimeStep{kMinTimeStep, kMaxTimeStep};
inline constexpr ValueRange kActuationHz{kMinActuationHz, kMaxActuationHz};
inline constexpr ValueRange kGravity{0.0, 1e3};
inline constexpr ValueRange kSolverIterations{1.0, 1000.0};
inline constexpr ValueRange kJointIterations{1.0, 100.0};
inline constexpr ValueRange kStartHeight{0.0, 1e3};
inline constexpr ValueRange kHoldSteps{0.0, 1000.0};
inline constexpr ValueRange kServoLimit{0.0, kUnbounded};  ///< servo speed, torque and gain
inline constexpr ValueRange kServoRangeDeg{0.0, 180.0};
inline constexpr ValueRange kSensorSigma{0.0, kUnbounded};
inline constexpr ValueRange kMotorFraction{0.0, 1.0};
inline constexpr ValueRange kDivergenceLimit{0.0, kUnbounded, true};  ///< speed, turn rate, separation
}  // namespace ranges

/// The first time field of `c` outside its range, or an evaluation shorter than one control period (it
/// would run no step): {field name, reason}. nullopt when the times make a meaningful evaluation.
std::optional<std::pair<std::string, std::string>> timeProblem(const SimConfig& c);

/// The name the `recolab` engine had before ReCoLab 0.9.0. Experiments, run databases, study files and
/// scripts written with it are still read: it names Engine::Recolab wherever an engine is named.
inline constexpr std::string_view kFormerRecolabEngineName = "robot";

/// The words of the enumerations above, in the JSON form and on the command line (common/words.hpp): the
/// one table each of them is written, read, offered and listed in error messages from, in the order a
/// choice offers them.
inline constexpr EnumWord<Engine> kEngineWords[] = {{Engine::Recolab, "recolab"},
                                                    {Engine::Bullet, "bullet"},
                                                    {Engine::Recolab, kFormerRecolabEngineName, true}};
inline constexpr EnumWord<JointSolver> kJointSolverWords[] = {{JointSolver::Articulated, "articulated"},
                                                              {JointSolver::Direct, "direct"},
                                                              {JointSolver::Sweeps, "sweeps"}};
inline constexpr EnumWord<ContactPoints> kContactPointsWords[] = {{ContactPoints::Fresh, "fresh"},
                                                                  {ContactPoints::Persistent, "persistent"}};
inline constexpr EnumWord<BulletContacts> kBulletContactsWords[] = {{BulletContacts::Robogen, "robogen"},
                                                                    {BulletContacts::Bullet, "bullet"}};
inline constexpr EnumWord<BulletSolver> kBulletSolverWords[] = {{BulletSolver::Dantzig, "dantzig"},
                                                                {BulletSolver::Sequential, "sequential"}};
inline constexpr EnumWord<FrictionBounds> kFrictionBoundsWords[] = {{FrictionBounds::Ode, "ode"},
                                                                    {FrictionBounds::Coupled, "coupled"}};
inline constexpr EnumWord<RowCouplings> kRowCouplingsWords[] = {{RowCouplings::Schur, "schur"},
                                                                {RowCouplings::Responses, "responses"}};
inline constexpr EnumWord<PartPlacement> kPartPlacementWords[] = {
    {PartPlacement::Robogen, "robogen"},
    {PartPlacement::Exact, "exact"},
    {PartPlacement::RobogenCapped, "robogen-1mm"}};
inline constexpr EnumWord<IrHits> kIrHitsWords[] = {{IrHits::Nearest, "nearest"},
                                                    {IrHits::Robogen, "robogen"}};

/// Each value's word ("recolab", "articulated", ...), as written.
inline std::string_view engineName(Engine e) {
  return wordOf(kEngineWords, e);
}
inline std::string_view jointSolverName(JointSolver s) {
  return wordOf(kJointSolverWords, s);
}
inline std::string_view contactPointsName(ContactPoints c) {
  return wordOf(kContactPointsWords, c);
}
inline std::string_view bulletContactsName(BulletContacts c) {
  return wordOf(kBulletContactsWords, c);
}
inline std::string_view bulletSolverName(BulletSolver s) {
  return wordOf(kBulletSolverWords, s);
}
inline std::string_view frictionBoundsName(FrictionBounds f) {
  return wordOf(kFrictionBoundsWords, f);
}
inline std::string_view rowCouplingsName(RowCouplings r) {
  return wordOf(kRowCouplingsWords, r);
}
inline std::string_view partPlacementName(PartPlacement p) {
  return wordOf(kPartPlacementWords, p);
}
inline std::string_view irHitsName(IrHits h) {
  return wordOf(kIrHitsWords, h);
}

/// The value a JSON or command-line word names (a former word too: "robot" names Engine::Recolab); nullopt
/// for any other word.
inline std::optional<Engine> engineFromName(std::string_view w) {
  return fromWord(kEngineWords, w);
}
inline std::optional<JointSolver> jointSolverFromName(std::string_view w) {
  return fromWord(kJointSolverWords, w);
}
inline std::optional<ContactPoints> contactPointsFromName(std::string_view w) {
  return fromWord(kContactPointsWords, w);
}
inline std::optional<BulletContacts> bulletContactsFromName(std::string_view w) {
  return fromWord(kBulletContactsWords, w);
}
inline std::optional<BulletSolver> bulletSolverFromName(std::string_view w) {
  return fromWord(kBulletSolverWords, w);
}
inline std::optional<FrictionBounds> frictionBoundsFromName(std::string_view w) {
  return fromWord(kFrictionBoundsWords, w);
}
inline std::optional<RowCouplings> rowCouplingsFromName(std::string_view w) {
  return fromWord(kRowCouplingsWords, w);
}
inline std::optional<PartPlacement> partPlacementFromName(std::string_view w) {
  return fromWord(kPartPlacementWords, w);
}
inline std::optional<IrHits> irHitsFromName(std::string_view w) {
  return fromWord(kIrHitsWords, w);
}

Json toJson(const SimConfig& c);
/// Throws FieldError for impossible values (timeStep ≤ 0, actuationHz ≤ 0, seconds ≤ 0, ...).
SimConfig simConfigFromJson(const JsonCursor& c);

}  // namespace recolab::sim
