// SPDX-License-Identifier: GPL-3.0-or-later
// RobotEngine::Impl: what a RobotEngine holds (robot_engine.hpp): the bodies, hinges and contacts, the
// step's constraint rows and the solvers' scratch, sized once when the robot is built so that a step never
// allocates. Its member functions are defined by concept:
// - robot_engine.cpp: building the engine from the RobotModel, reset, the public API;
// - robot_engine_step.cpp: the step: the hinge, servo, contact and friction rows set up from the bodies'
//   state, the Gauss-Seidel iterations over them (physics revisions 1-5) and the integration;
// - robot_engine_articulated.cpp: the servo, contact and friction rows solved on the articulated robot
//   (the hinges solved directly; physics revision 6 on) and the direct hinge solve's motors (revision 5).
// Internal to the simulator.

#pragma once

#include <cstddef>
#include <vector>

#include "engine_bodies.hpp"
#include "engine_lanes.hpp"
#include "hinge_system.hpp"
#include "robot_contacts.hpp"
#include "robot_engine.hpp"
#include "robot_model.hpp"
#include "row_lcp.hpp"

namespace recolab::sim::detail {

struct RobotEngine::Impl {
  using Lane = lanes::Lane;
  using Row = lanes::Row;
  using DeltaV = lanes::DeltaV;

  EngineParams params;

  std::vector<Body> bodies;
  std::vector<Joint> joints;
  Contacts contacts{bodies, params};  // after `bodies` and `params`

  // Solver scratch (sized once, reused).
  std::vector<Row> jointRows, contactRows, frictionRows;
  // A hinge's rows (consecutive rows on the same two bodies) as one group: Gauss-Seidel over them in order,
  // with each row's velocity error after the earlier rows' impulses obtained from their couplings instead of
  // from the updated body velocities. That is the same sequence of updates (to rounding), but the rows' dot
  // products no longer wait on each other: see solveGroup().
  static constexpr int kMaxGroup = 6;  // rows of a powered hinge
  struct RowGroup {
    int first = 0, count = 0;
    int a = 0, b = 0;
    bool single = false;                        // side B is fixed
    float coupling[kMaxGroup][kMaxGroup] = {};  // [i][k], k < i: J_i·M⁻¹J_kᵀ / (J_i M⁻¹ J_iᵀ)
  };
  std::vector<RowGroup> jointGroups;
  std::vector<int> hingeFirst;  // each hinge's first row in jointRows (this step)
  std::vector<int> motorRows;   // the motor rows in jointRows (this step)
  std::vector<int> motorHinge;  // the hinge of each

  // The hinges' pivot and axis rows as one system, factorised once per step (hinge_system.hpp).
  static constexpr int kPivotRows = HingeSystem::kRows;
  HingeSystem direct;

  // The motors on the jointed robot (direct joint solver): a motor's impulse also moves the hinge rows'
  // impulses so that every hinge keeps holding, so its effective mass is that of the articulated robot,
  // J_m (M⁻¹ − M⁻¹Jᵀ A⁻¹ J M⁻¹) J_mᵀ, and a unit impulse changes every body's velocity (its response, w_m).
  // Gauss-Seidel on these rows converges the servos without disturbing the hinges.
  struct Motor {
    int row = 0;
    double mass = 0;  // 1 / (J_m · w_m)
  };
  std::vector<Motor> motors;
  std::vector<DeltaV> motorResponse;  // motors × (bodies + fixed)

  // The motor, contact and friction rows' LCP on the articulated robot (row_lcp.hpp).
  RowLcp art;

  std::vector<Point*> contactPoints;  // the point behind each contact row
  std::vector<DeltaV> dv, push;       // bodies, then the fixed body

  // Per-step body state in SSE form for building rows.
  struct alignas(16) BodyLanes {
    Lane pos, vExt, w, wExt;  // centre of mass; linear velocity with, angular without and with this step's
                              // external impulses
    Lane inv0, inv1, inv2;    // columns of the world inverse inertia
    float invMass = 0;
  };
  std::vector<BodyLanes> bodyLanes;

  // ---- robot_engine.cpp: building, reset ----------------------------------------------------------------

  Impl(const RobotModel& model, const std::vector<RayBox>& arena, const btTransform& startFrame,
       const EngineParams& p);
  void reset();
  float hingeAngle(int j) const;

  // ---- shared by the step and the articulated solve ------------------------------------------------------

  int fixedBody() const { return static_cast<int>(bodies.size()); }

  void updateInertia(Body& b) {
    b.invInertiaWorld = b.pose.getBasis().scaled(b.invInertia) * b.pose.getBasis().transpose();
  }

  // Solves every hinge's pivot and axis rows exactly for the current velocity changes `v` and applies the
  // impulses.
  void solveJointsDirect(DeltaV* v) {
    double* x = direct.x.data();
    direct.residuals(jointRows.data(), v, x, 1);
    direct.substitute(x);
    direct.applyImpulses(jointRows.data(), x, v);
  }

  // The member functions declared inline below are called in their own file alone and defined there:
  // inline, as when they were defined in the class body, so that they stay inlined where they are called
  // (the step's helpers run per body, hinge, contact point or row group).

  // ---- robot_engine_step.cpp: the step --------------------------------------------------------------------

  void step();
  inline btVector3 gyroscopic(const Body& b, btScalar dt) const;
  inline void prepareBodies();
  static inline Lane inertiaTimes(const BodyLanes& b, Lane x);
  template <bool kLinear = true>
  inline float setRow(Row& row, int a, int b, Lane linA, Lane angA, Lane linB, Lane angB,
                      bool torqueExt) const;
  inline void hingeRows(const Joint& j);
  inline void addContactRows(const Manifold& m, Point& pt);
  inline void addGroup(std::vector<RowGroup>& groups, const std::vector<Row>& rows, int first, int count);
  inline bool solveGroup(const RowGroup& g, std::vector<Row>& all, DeltaV* v);
  inline void integrateBodies(bool split);

  // ---- robot_engine_articulated.cpp: the rows on the articulated robot ---------------------------------

  void solveArticulated(DeltaV* v);
  void prepareMotors();
  bool solveMotorsDirect(DeltaV* v);
  void growArticulated(std::size_t m);  // also for the constructor's sizes
  template <typename... Lists>
  inline void articulatedResponse(const Row& mr, DeltaV* w, const Lists&... hinges);
  template <typename Solution>
  inline void responseFromHinges(const Row& mr, DeltaV* w, const Solution& x);
  inline void articulatedResponses(int m, int firstContact, DeltaV* v);
  inline void responseCouplings(int m, const DeltaV* v);
  inline void schurCouplings(int m, const DeltaV* v);
  inline void solveRows(int m, int firstFriction);
  inline void finishArticulated(DeltaV* v, int m);
};

}  // namespace recolab::sim::detail
