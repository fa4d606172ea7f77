// SPDX-License-Identifier: GPL-3.0-or-later
// RobotEngine (robot_engine.hpp): the engine built from the RobotModel (its bodies, hinges, collision boxes
// and the arena's boxes, every buffer of a step sized once), reset to the start, and the public API. The
// step is in robot_engine_step.cpp, the articulated solve in robot_engine_articulated.cpp, the engine's
// state in robot_engine_impl.hpp.
#include "robot_engine.hpp"

#include <LinearMath/btMatrix3x3.h>

#include <memory>

#include "bullet_math.hpp"
#include "robot_engine_impl.hpp"

namespace recolab::sim::detail {

RobotEngine::Impl::Impl(const RobotModel& model, const std::vector<RayBox>& arena,
                        const btTransform& startFrame, const EngineParams& p)
    : params(p) {
  const btVector3 g(0, 0, -p.gravity);
  for (const auto& mb : model.bodies) {
    Body b;
    b.start = startFrame * bt(mb.pose);
    b.pose = b.start;
    const btScalar mass = static_cast<btScalar>(mb.mass);
    b.invMass = btScalar(1) / mass;
    b.inertia = bt(mb.inertia);
    for (int i = 0; i < 3; ++i) b.invInertia[i] = b.inertia[i] != 0 ? btScalar(1) / b.inertia[i] : 0;
    b.gravityForce = g * (btScalar(1) / b.invMass);
    bodies.push_back(b);
    for (const auto& box : mb.boxes) {
      auto x = std::make_unique<Box>(bt(box.halfExtents), box.cylinder);
      x->body = static_cast<int>(bodies.size()) - 1;
      x->part = box.part;
      x->setLocal(bt(box.pose));
      x->radius = x->half.length();
      contacts.boxes.push_back(std::move(x));
    }
  }
  for (const auto& j : model.joints) {
    Joint joint;
    joint.a = j.bodyA;
    joint.b = j.bodyB;
    joint.frameA = bt(j.frameA);
    joint.frameB = bt(j.frameB);
    joints.push_back(joint);
  }
  if (p.directJoints) direct.analyse(joints, static_cast<int>(model.bodies.size()));
  for (const auto& s : arena) {
    auto x = std::make_unique<ArenaBox>(bt(s.halfExtents));
    x->pose = bt(s);
    boxAabb(x->pose, x->half, x->aabbMin, x->aabbMax);
    contacts.arenaBoxes.push_back(std::move(x));
  }
  // Bounding spheres and box ranges of the bodies.
  const auto& boxes = contacts.boxes;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    Body& b = bodies[static_cast<std::size_t>(boxes[i]->body)];
    if (b.boxCount == 0) b.firstBox = static_cast<int>(i);
    ++b.boxCount;
    b.radius = btMax(b.radius, boxes[i]->local.getOrigin().length() + boxes[i]->half.length());
  }
  // Breaking thresholds: Bullet's relative one, a fraction of the radius of the body's bounding sphere
  // (about the centre of its local bounding box) plus that centre's distance from the centre of mass.
  for (Body& b : bodies) {
    btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi = -lo;
    for (int i = b.firstBox; i < b.firstBox + b.boxCount; ++i) {
      btVector3 bl, bh;
      boxAabb(boxes[static_cast<std::size_t>(i)]->local, boxes[static_cast<std::size_t>(i)]->half, bl, bh);
      lo.setMin(bl);
      hi.setMax(bh);
    }
    const btVector3 centre = (lo + hi) * btScalar(0.5);
    b.threshold = p.breakingFactor * ((hi - lo).length() * btScalar(0.5) + centre.length());
  }
  contacts.build(joints);
  const std::size_t fixed = bodies.size() + 1;
  dv.resize(fixed);
  push.resize(fixed);
  // Every buffer at its largest now, so a step never allocates.
  const std::size_t manifolds = contacts.floorManifolds.size() + contacts.pairManifolds.size();
  contacts.active.reserve(manifolds);
  jointRows.reserve(6 * joints.size());
  jointGroups.reserve(joints.size());
  hingeFirst.resize(joints.size());
  motorRows.reserve(joints.size());
  motorHinge.reserve(joints.size());
  motors.reserve(joints.size());
  motorResponse.resize(joints.size() * (bodies.size() + 1));
  art.symmetricSolves = p.schurRows;
  if (p.articulatedRows) growArticulated(joints.size() + 3 * 4 * kMaxPoints);
  contactRows.reserve(kMaxPoints * manifolds);
  contactPoints.reserve(kMaxPoints * manifolds);
  frictionRows.reserve(2 * kMaxPoints * manifolds);
  bodyLanes.reserve(bodies.size());
  reset();
}

void RobotEngine::Impl::reset() {
  for (Body& b : bodies) {
    b.pose = b.start;
    b.orientation = b.start.getRotation();
    b.v.setZero();
    b.w.setZero();
    updateInertia(b);
  }
  for (Joint& j : joints) {
    j.motor = false;
    j.velocity = 0;
    j.maxImpulse = 0;
  }
  contacts.reset();
}

float RobotEngine::Impl::hingeAngle(int j) const {
  const Joint& joint = joints[static_cast<std::size_t>(j)];
  const btMatrix3x3& ra = bodies[static_cast<std::size_t>(joint.a)].pose.getBasis();
  const btMatrix3x3& rb = bodies[static_cast<std::size_t>(joint.b)].pose.getBasis();
  const btVector3 ref0 = ra * joint.frameA.getBasis().getColumn(0);
  const btVector3 ref1 = ra * joint.frameA.getBasis().getColumn(1);
  const btVector3 swing = rb * joint.frameB.getBasis().getColumn(1);
  return btAtan2(swing.dot(ref0), swing.dot(ref1));
}

RobotEngine::RobotEngine(const RobotModel& model, const std::vector<RayBox>& statics,
                         const btTransform& start, const EngineParams& params)
    : impl_(std::make_unique<Impl>(model, statics, start, params)) {}
RobotEngine::~RobotEngine() = default;

void RobotEngine::reset() {
  impl_->reset();
}
void RobotEngine::step() {
  impl_->step();
}
void RobotEngine::setMotor(int j, bool on, float velocity, float maxImpulse) {
  auto& joint = impl_->joints[static_cast<std::size_t>(j)];
  joint.motor = on;
  joint.velocity = velocity;
  joint.maxImpulse = maxImpulse;
}
int RobotEngine::bodyCount() const {
  return static_cast<int>(impl_->bodies.size());
}
const btTransform& RobotEngine::pose(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].pose;
}
const btVector3& RobotEngine::linearVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].v;
}
const btVector3& RobotEngine::angularVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)].w;
}
float RobotEngine::hingeAngle(int j) const {
  return impl_->hingeAngle(j);
}
void RobotEngine::hingePivots(int j, btVector3& onA, btVector3& onB) const {
  const auto& joint = impl_->joints[static_cast<std::size_t>(j)];
  onA = impl_->bodies[static_cast<std::size_t>(joint.a)].pose * joint.frameA.getOrigin();
  onB = impl_->bodies[static_cast<std::size_t>(joint.b)].pose * joint.frameB.getOrigin();
}
int RobotEngine::contactCount() const {
  return static_cast<int>(impl_->contactRows.size());
}

}  // namespace recolab::sim::detail