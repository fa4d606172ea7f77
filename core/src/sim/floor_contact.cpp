// SPDX-License-Identifier: GPL-3.0-or-later
#include "floor_contact.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>

#include <new>

namespace recolab::sim::detail {

namespace {

class FloorCompoundAlgorithm final : public btCollisionAlgorithm {
 public:
  FloorCompoundAlgorithm(const btCollisionAlgorithmConstructionInfo& ci,
                         const btCollisionObjectWrapper* compound)
      : btCollisionAlgorithm(ci) {
    const auto* shape = static_cast<const btCompoundShape*>(compound->getCollisionShape());
    manifolds_.resize(shape->getNumChildShapes(), nullptr);
  }

  ~FloorCompoundAlgorithm() override {
    for (int i = 0; i < manifolds_.size(); ++i) {
      if (manifolds_[i]) m_dispatcher->releaseManifold(manifolds_[i]);
    }
  }

  FloorCompoundAlgorithm(const FloorCompoundAlgorithm&) = delete;
  FloorCompoundAlgorithm& operator=(const FloorCompoundAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo&, btManifoldResult* result) override {
    // Contacts are reported with the pair's own order; `compoundIsA` says which side the robot is on.
    const bool compoundIsA = body0->getCollisionShape()->isCompound();
    const btCollisionObjectWrapper* robot = compoundIsA ? body0 : body1;
    const btCollisionObjectWrapper* floor = compoundIsA ? body1 : body0;
    const auto* shape = static_cast<const btCompoundShape*>(robot->getCollisionShape());
    const auto* plane = static_cast<const btStaticPlaneShape*>(floor->getCollisionShape());
    const btTransform& floorPose = floor->getWorldTransform();
    const btVector3 up = floorPose.getBasis() * plane->getPlaneNormal();
    const btScalar level = up.dot(floorPose.getOrigin()) + plane->getPlaneConstant();
    // The normal on B points from B towards A.
    const btVector3 normalOnB = compoundIsA ? up : -up;
    const btTransform& robotPose = robot->getWorldTransform();
    // For a quick first test: the floor's normal in the body's frame, and the body origin's height.
    const btVector3 upInBody = robotPose.getBasis().transpose() * up;
    const btScalar bodyHeight = up.dot(robotPose.getOrigin()) - level;

    for (int i = 0; i < manifolds_.size(); ++i) {
      // Every child of a robot body is a box or a cylinder along x (built so in bullet_engine.cpp).
      const btCollisionShape* childShape = shape->getChildShape(i);
      const bool cylinder = childShape->getShapeType() == CYLINDER_SHAPE_PROXYTYPE;
      const btVector3 h = cylinder
                              ? static_cast<const btCylinderShape*>(childShape)->getHalfExtentsWithMargin()
                              : static_cast<const btBoxShape*>(childShape)->getHalfExtentsWithMargin();
      btPersistentManifold*& manifold = manifolds_[i];
      const btTransform& child = shape->getChildTransform(i);
      if (manifold == nullptr || manifold->getNumContacts() == 0) {
        // Clearly above the floor with nothing to keep: the full test below would do nothing either. The
        // margin covers the rounding difference between this and the full test.
        const btMatrix3x3& c = child.getBasis();
        const btScalar low =
            bodyHeight + upInBody.dot(child.getOrigin()) -
            (btFabs(upInBody.dot(c.getColumn(0))) * h.x() + btFabs(upInBody.dot(c.getColumn(1))) * h.y() +
             btFabs(upInBody.dot(c.getColumn(2))) * h.z());
        if (low > kQuickTestMargin) continue;
      }
      const btTransform pose = robotPose * child;
      const btMatrix3x3& r = pose.getBasis();
      // Height of the box's centre above the floor and its half-extent along the floor's normal.
      const btVector3 ax = r.getColumn(0), ay = r.getColumn(1), az = r.getColumn(2);
      const btScalar dx = ax.dot(up) * h.x(), dy = ay.dot(up) * h.y(), dz = az.dot(up) * h.z();
      const btScalar centre = up.dot(pose.getOrigin()) - level;
      const btScalar reach = btFabs(dx) + btFabs(dy) + btFabs(dz);
      if (manifold == nullptr) {
        if (centre - reach > 0) continue;  // not touching yet: nothing to do
        manifold = m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
      }
      result->setPersistentManifold(manifold);
      const btScalar breaking = manifold->getContactBreakingThreshold();
      if (centre - reach > breaking) {
        // No corner is within reach: every point the manifold holds would break on refresh.
        manifold->clearManifold();
        continue;
      }
      if (compoundIsA)
        result->setShapeIdentifiersA(-1, i);
      else
        result->setShapeIdentifiersB(-1, i);
      if (cylinder) {
        btVector3 points[4];
        btScalar distances[4];
        const int n = cylinderFloorPoints(pose.getOrigin(), ax, h.x(), h.y(), up, level, points, distances);
        for (int k = 0; k < n; ++k)
          result->addContactPoint(normalOnB, compoundIsA ? points[k] - up * distances[k] : points[k],
                                  distances[k]);
        result->refreshContactPoints();
        continue;
      }
      for (int corner = 0; corner < 8; ++corner) {
        const btScalar sx = (corner & 1) ? 1 : -1, sy = (corner & 2) ? 1 : -1, sz = (corner & 4) ? 1 : -1;
        const btScalar distance = centre + sx * dx + sy * dy + sz * dz;
        if (distance > 0) continue;
        const btVector3 point = pose.getOrigin() + ax * (sx * h.x()) + ay * (sy * h.y()) + az * (sz * h.z());
        // Point on B: the corner itself when the robot is B, its foot on the floor when the floor is B.
        const btVector3 onB = compoundIsA ? point - up * distance : point;
        result->addContactPoint(normalOnB, onB, distance);
      }
      result->refreshContactPoints();
    }
  }

  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;  // no continuous collision detection (the robot's parts are slow compared with a 5 ms step)
  }

  void getAllContactManifolds(btManifoldArray& out) override {
    for (int i = 0; i < manifolds_.size(); ++i) {
      if (manifolds_[i]) out.push_back(manifolds_[i]);
    }
  }

 private:
  btAlignedObjectArray<btPersistentManifold*> manifolds_;  // per child box, created at its first contact
};

struct CreateFloorCompound final : btCollisionAlgorithmCreateFunc {
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override {
    void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(FloorCompoundAlgorithm));
    return new (memory) FloorCompoundAlgorithm(ci, body0->getCollisionShape()->isCompound() ? body0 : body1);
  }
};

CreateFloorCompound gCreateFloorCompound;

}  // namespace

int cylinderFloorPoints(const btVector3& centre, const btVector3& axis, btScalar halfLength, btScalar radius,
                        const btVector3& up, btScalar level, btVector3 points[4], btScalar distances[4]) {
  const btScalar along = axis.dot(up);
  const btScalar height = up.dot(centre) - level;
  if (btFabs(along) >= btScalar(0.999)) {
    // Standing on an end: the lower disc's rim at the world axis least aligned with the cylinder's and
    // the one across it, both ways.
    const btScalar sign = along > 0 ? -1 : 1;
    const btVector3 disc = centre + axis * (sign * halfLength);
    const btScalar d = height + sign * along * halfLength;
    if (d > 0) return 0;
    const btVector3 a = axis.absolute();
    btVector3 x(0, 0, 0);
    x[a.minAxis()] = 1;
    const btVector3 y = axis.cross(x);
    const btVector3 rim[4] = {x * radius, y * radius, -x * radius, -y * radius};
    for (int i = 0; i < 4; ++i) {
      points[i] = disc + rim[i];
      distances[i] = d;
    }
    return 4;
  }
  // Tilted or lying: the downhill direction in the discs' plane reaches each disc's deepest rim point.
  btVector3 down = -up + axis * along;
  down.normalize();
  int n = 0;
  for (const btScalar side : {btScalar(1), btScalar(-1)}) {
    const btVector3 p = centre + axis * (side * halfLength) + down * radius;
    const btScalar d = up.dot(p) - level;
    if (d > 0) continue;
    points[n] = p;
    distances[n] = d;
    ++n;
  }
  return n;
}

void registerFloorContacts(btCollisionDispatcher& dispatcher) {
  dispatcher.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, STATIC_PLANE_PROXYTYPE,
                                         &gCreateFloorCompound);
  dispatcher.registerCollisionCreateFunc(STATIC_PLANE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE,
                                         &gCreateFloorCompound);
}

}  // namespace recolab::sim::detail
