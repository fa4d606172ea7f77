// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's bodies (one per group of welded links), their collision boxes, the arena's boxes and
// the hinges, as a step sees them (robot_engine.cpp builds them from the RobotModel, robot_contacts.cpp finds
// their contacts). Internal to the simulator: Bullet's LinearMath and shape types are used for the
// geometry; none leaves core/src/sim.

#pragma once

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <LinearMath/btTransform.h>

#include <cstdint>
#include <memory>

namespace recolab::sim::detail {

struct Body {
  btTransform pose = btTransform::getIdentity(), start = btTransform::getIdentity();
  btQuaternion orientation = btQuaternion::getIdentity();  // of `pose`, kept so it is not re-derived
  btVector3 v{0, 0, 0}, w{0, 0, 0};
  btScalar invMass = 0;
  btVector3 inertia{0, 0, 0}, invInertia{0, 0, 0};  // principal, body frame
  btMatrix3x3 invInertiaWorld = btMatrix3x3::getIdentity();
  btVector3 extLin{0, 0, 0}, extAng{0, 0, 0};  // gravity and gyroscopic impulses of this step
  btVector3 gravityForce{0, 0, 0};
  btScalar radius = 0;             // of a sphere about the centre of mass holding all its boxes
  btScalar threshold = 0;          // contact breaking threshold of its points, m
  int firstBox = 0, boxCount = 0;  // its boxes, contiguous in `boxes`
};
struct Box {
  Box(const btVector3& h, bool isCylinder) : half(h), shape(h), cylinder(isCylinder) {
    if (cylinder) cylinderShape = std::make_unique<btCylinderShapeX>(h);
  }
  void setLocal(const btTransform& t) {
    local = t;
    for (int c = 0; c < 8; ++c) {
      const btVector3 s((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                        (c & 4) ? half.z() : -half.z());
      corners[c] = t(s);
    }
  }
  btVector3 corners[8];  // in the body frame, corner c at (±x, ±y, ±z) by its bits 0, 1, 2
  int body = 0;
  int part = 0;  // the robot part it belongs to (RoboGen's self-collision rule)
  btTransform local = btTransform::getIdentity();  // in the body frame
  btVector3 half;
  btBoxShape shape;
  // A cylinder along the box's x (half length half.x(), radius half.y()); the box above bounds it.
  bool cylinder = false;
  std::unique_ptr<btCylinderShapeX> cylinderShape;
  const btConvexShape& convex() const {
    return cylinder ? static_cast<const btConvexShape&>(*cylinderShape) : shape;
  }
  btTransform world = btTransform::getIdentity();
  btVector3 aabbMin{0, 0, 0}, aabbMax{0, 0, 0};
  std::uint64_t worldStep = ~0ull, aabbStep = ~0ull;  // the step each was computed for
  btScalar radius = 0;                                // of its bounding sphere
};
struct ArenaBox {
  explicit ArenaBox(const btVector3& h) : half(h), shape(h) {}
  btTransform pose = btTransform::getIdentity();
  btVector3 half;
  btBoxShape shape;
  btVector3 aabbMin{0, 0, 0}, aabbMax{0, 0, 0};
};
struct Joint {
  int a = 0, b = 0;
  btTransform frameA = btTransform::getIdentity(), frameB = btTransform::getIdentity();
  bool motor = false;
  float velocity = 0, maxImpulse = 0;
};

/// The world AABB of a box of half extents `half` at pose `t`.
inline void boxAabb(const btTransform& t, const btVector3& half, btVector3& lo, btVector3& hi) {
  const btMatrix3x3& r = t.getBasis();
  btVector3 e;
  for (int i = 0; i < 3; ++i)
    e[i] = btFabs(r[i][0]) * half[0] + btFabs(r[i][1]) * half[1] + btFabs(r[i][2]) * half[2];
  lo = t.getOrigin() - e;
  hi = t.getOrigin() + e;
}

}  // namespace recolab::sim::detail
