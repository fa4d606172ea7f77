// SPDX-License-Identifier: GPL-3.0-or-later
// The robot-floor contacts (FloorCompoundAlgorithm) against hand-placed boxes: which corners touch, where,
// how deep, with which normal, in both pair orders, through Bullet's own collision pipeline.

#include "sim/floor_contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace recolab::sim::detail {
namespace {

struct Contact {
  btVector3 onRobot, onFloor, normalOnFloor;  // normal pointing from the floor into the robot
  btScalar distance;
};

// A world with only the floor plane and one compound robot of one box (half extents h) at `pose`, added in
// the given order, after one collision pass.
class Scene {
 public:
  Scene(const btVector3& h, const btTransform& childPose, const btTransform& pose, bool floorFirst)
      : dispatcher_(&config_),
        broadphase_(4),
        world_(&dispatcher_, &broadphase_, &config_),
        box_(h),
        compound_(false, 1),
        plane_(btVector3(0, 0, 1), 0) {
    registerFloorContacts(dispatcher_);
    compound_.addChildShape(childPose, &box_);
    robot_.setCollisionShape(&compound_);
    robot_.setWorldTransform(pose);
    floor_.setCollisionShape(&plane_);
    if (floorFirst) world_.addCollisionObject(&floor_);
    world_.addCollisionObject(&robot_);
    if (!floorFirst) world_.addCollisionObject(&floor_);
  }
  ~Scene() {
    world_.removeCollisionObject(&robot_);
    world_.removeCollisionObject(&floor_);
  }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  std::vector<Contact> contacts() {
    world_.performDiscreteCollisionDetection();
    std::vector<Contact> out;
    for (int m = 0; m < dispatcher_.getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher_.getManifoldByIndexInternal(m);
      const bool robotIsA = manifold->getBody0() == &robot_;
      EXPECT_EQ(robotIsA ? manifold->getBody1() : manifold->getBody0(), &floor_);
      for (int i = 0; i < manifold->getNumContacts(); ++i) {
        const btManifoldPoint& p = manifold->getContactPoint(i);
        // Bullet's normal on B points from B to A.
        out.push_back({robotIsA ? p.getPositionWorldOnA() : p.getPositionWorldOnB(),
                       robotIsA ? p.getPositionWorldOnB() : p.getPositionWorldOnA(),
                       robotIsA ? p.m_normalWorldOnB : -p.m_normalWorldOnB, p.getDistance()});
      }
    }
    return out;
  }
  int manifolds() const { return dispatcher_.getNumManifolds(); }

 private:
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btSimpleBroadphase broadphase_;
  btCollisionWorld world_;
  btBoxShape box_;
  btCompoundShape compound_;
  btStaticPlaneShape plane_;
  btCollisionObject robot_, floor_;
};

constexpr btScalar kTol = 1e-6f;

// The box's corners in the world, computed independently of the algorithm.
std::vector<btVector3> corners(const btVector3& h, const btTransform& world) {
  std::vector<btVector3> out;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) out.push_back(world(btVector3(sx * h.x(), sy * h.y(), sz * h.z())));
  return out;
}

void expectContactsAreTheLowCorners(Scene& scene, const std::vector<btVector3>& all) {
  std::vector<btVector3> expected;
  for (const auto& c : all)
    if (c.z() <= 0) expected.push_back(c);
  const std::vector<Contact> got = scene.contacts();
  ASSERT_EQ(got.size(), std::min<std::size_t>(expected.size(), 4));
  for (const Contact& c : got) {
    const auto match = std::find_if(expected.begin(), expected.end(),
                                    [&](const btVector3& e) { return (e - c.onRobot).length() < kTol; });
    EXPECT_NE(match, expected.end()) << "contact at " << c.onRobot.x() << " " << c.onRobot.y() << " "
                                     << c.onRobot.z() << " is not a corner below the floor";
    EXPECT_NEAR(c.distance, c.onRobot.z(), kTol);
    EXPECT_NEAR(c.onFloor.x(), c.onRobot.x(), kTol);
    EXPECT_NEAR(c.onFloor.y(), c.onRobot.y(), kTol);
    EXPECT_NEAR(c.onFloor.z(), 0, kTol);
    EXPECT_NEAR((c.normalOnFloor - btVector3(0, 0, 1)).length(), 0, kTol);
  }
}

TEST(FloorContact, FlatBoxTouchesWithItsFourLowerCornersInBothPairOrders) {
  const btVector3 h(0.05f, 0.03f, 0.02f);
  const btTransform child(btQuaternion::getIdentity(), btVector3(0.01f, -0.02f, 0));
  // 1 mm into the floor, turned about z so the corners are not axis-aligned.
  const btTransform pose(btQuaternion(btVector3(0, 0, 1), 0.3f), btVector3(0.2f, 0.1f, 0.019f));
  for (bool floorFirst : {false, true}) {
    SCOPED_TRACE(floorFirst ? "floor is body 0" : "robot is body 0");
    Scene scene(h, child, pose, floorFirst);
    expectContactsAreTheLowCorners(scene, corners(h, pose * child));
    for (const Contact& c : scene.contacts()) EXPECT_NEAR(c.distance, -0.001, kTol);
  }
}

TEST(FloorContact, BoxOnAnEdgeTouchesWithTwoCornersAndOnACornerWithOne) {
  const btVector3 h(0.04f, 0.04f, 0.04f);
  const btTransform child = btTransform::getIdentity();
  const btScalar quarter = std::numbers::pi_v<btScalar> / 4;
  // Rolled 45° about x: the lowest edge runs along x, 0.5 mm below the floor.
  const btScalar edgeHeight = h.z() * std::sqrt(btScalar(2)) - 0.0005f;
  const btTransform onEdge(btQuaternion(btVector3(1, 0, 0), quarter), btVector3(0, 0, edgeHeight));
  Scene edge(h, child, onEdge, false);
  expectContactsAreTheLowCorners(edge, corners(h, onEdge));
  EXPECT_EQ(edge.contacts().size(), 2u);

  // Standing on a corner: the body diagonal vertical.
  const btVector3 diagonal = btVector3(1, 1, 1).normalized();
  const btQuaternion toVertical(diagonal.cross(btVector3(0, 0, 1)).normalized(),
                                std::acos(diagonal.dot(btVector3(0, 0, 1))));
  const btTransform onCorner(toVertical, btVector3(0, 0, h.length() - 0.0005f));
  Scene corner(h, child, onCorner, true);
  expectContactsAreTheLowCorners(corner, corners(h, onCorner));
  EXPECT_EQ(corner.contacts().size(), 1u);
}

TEST(FloorContact, BoxAboveTheFloorHasNoContactAndNoManifold) {
  const btVector3 h(0.05f, 0.05f, 0.02f);
  const btTransform pose(btQuaternion::getIdentity(), btVector3(0, 0, 0.05f));
  Scene scene(h, btTransform::getIdentity(), pose, false);
  EXPECT_TRUE(scene.contacts().empty());
  EXPECT_EQ(scene.manifolds(), 0);
}

}  // namespace
}  // namespace recolab::sim::detail
