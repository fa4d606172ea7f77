// SPDX-License-Identifier: GPL-3.0-or-later
// The face-axis culling of box pairs (boxFacesSeparate) against hand-placed boxes and against the exact
// test it stands in front of, Bullet's btBoxBoxDetector (ODE's dBoxBox): a pair it calls apart must get no
// point from the exact test, or the recolab engine's contacts would change.

#include <BulletCollision/CollisionDispatch/btBoxBoxDetector.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "sim/robot_contacts.hpp"

namespace recolab::sim::detail {
namespace {

struct CountPoints final : btDiscreteCollisionDetectorInterface::Result {
  int points = 0;
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3&, const btVector3&, btScalar) override { ++points; }
};

int exactPoints(const btTransform& ta, const btVector3& ha, const btTransform& tb, const btVector3& hb) {
  btBoxShape a(ha), b(hb);
  btBoxBoxDetector detector(&a, &b);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = ta;
  input.m_transformB = tb;
  CountPoints out;
  detector.getClosestPoints(input, out, nullptr);
  return out.points;
}

btTransform at(btScalar x, btScalar y, btScalar z, const btQuaternion& q = btQuaternion::getIdentity()) {
  return btTransform(q, btVector3(x, y, z));
}

TEST(BoxFacesSeparate, HandPlacedCubes) {
  const btVector3 h(0.05f, 0.05f, 0.05f);
  const btTransform a = at(1, 2, 0.3f);
  // Side by side along x: touching at a centre distance of 0.1 m.
  EXPECT_TRUE(boxFacesSeparate(a, h, at(1.11f, 2, 0.3f), h));    // 1 cm apart
  EXPECT_FALSE(boxFacesSeparate(a, h, at(1.099f, 2, 0.3f), h));  // 1 mm into each other
  // Apart by less than the slack (a few micrometres at this distance from the origin): left to the exact
  // test.
  EXPECT_FALSE(boxFacesSeparate(a, h, at(1.1000005f, 2, 0.3f), h));
  // B turned 45° about z reaches 0.05·√2 = 0.0707 m along x: apart beyond 0.1207 m.
  const btQuaternion turned(btVector3(0, 0, 1), btScalar(M_PI / 4));
  EXPECT_TRUE(boxFacesSeparate(a, h, at(1.13f, 2, 0.3f, turned), h));
  EXPECT_FALSE(boxFacesSeparate(a, h, at(1.115f, 2, 0.3f, turned), h));
  // Apart along B's own face axis only: A turned 45° about z, B flat, one above the other's corner.
  EXPECT_TRUE(boxFacesSeparate(at(1, 2, 0.3f, turned), h, at(1, 2, 0.43f), h));
  // Both orders give the same answer.
  EXPECT_TRUE(boxFacesSeparate(at(1.13f, 2, 0.3f, turned), h, a, h));
  EXPECT_FALSE(boxFacesSeparate(at(1.115f, 2, 0.3f, turned), h, a, h));
}

// Random pairs of boxes of a robot's sizes (2 mm to 6 cm half extents) anywhere within 5 m of the origin,
// B's centre within 15 cm of A's: wherever the face axes call a pair apart, the exact test finds no point;
// and they call apart most of the pairs the exact test finds apart.
TEST(BoxFacesSeparate, NeverHidesAPointOfTheExactTest) {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<float> unit(-1, 1), half(0.002f, 0.06f);
  std::normal_distribution<float> normal(0, 1);
  auto rotation = [&] {
    btQuaternion q(normal(rng), normal(rng), normal(rng), normal(rng));
    return q.normalized();
  };
  int apart = 0, touching = 0, exactApart = 0, hidden = 0;
  for (int n = 0; n < 40000; ++n) {
    const btVector3 ha(half(rng), half(rng), half(rng)), hb(half(rng), half(rng), half(rng));
    const btVector3 ca(5 * unit(rng), 5 * unit(rng), 5 * unit(rng));
    btVector3 offset(unit(rng), unit(rng), unit(rng));
    offset *= 0.15f;
    const btTransform ta(rotation(), ca), tb(rotation(), ca + offset);
    const bool separate = boxFacesSeparate(ta, ha, tb, hb);
    const int points = exactPoints(ta, ha, tb, hb);
    if (separate) ++apart;
    if (points > 0) ++touching;
    if (points == 0) ++exactApart;
    if (separate && points > 0) ++hidden;
  }
  std::cout << "face axes call apart " << apart << " of " << exactApart
            << " pairs the exact test finds apart; " << touching << " touching\n";
  EXPECT_EQ(hidden, 0);
  EXPECT_GT(touching, 1000);
  EXPECT_GT(apart, exactApart * 3 / 4);
}

// Grazing pairs, B placed along A's face normal so that the two are a hair's breadth apart or into each
// other (±0.1 µm to ±1 mm): the culling must never claim a pair the exact test finds touching.
TEST(BoxFacesSeparate, GrazingPairsAreLeftToTheExactTest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1, 1), half(0.002f, 0.06f), exponent(-7, -3);
  std::normal_distribution<float> normal(0, 1);
  int hidden = 0, touching = 0;
  for (int n = 0; n < 20000; ++n) {
    const btVector3 ha(half(rng), half(rng), half(rng)), hb(half(rng), half(rng), half(rng));
    const btQuaternion q = btQuaternion(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const btTransform ta(q, btVector3(5 * unit(rng), 5 * unit(rng), unit(rng)));
    const int axis = n % 3;
    const btScalar gap = (n % 2 ? 1 : -1) * std::pow(10.0f, exponent(rng));
    // B axis-aligned with A, beside A's face `axis`, offset sideways by less than the faces' overlap.
    btVector3 local(0, 0, 0);
    local[axis] = ha[axis] + hb[axis] + gap;
    local[(axis + 1) % 3] = 0.5f * unit(rng) * ha[(axis + 1) % 3];
    const btTransform tb(q, ta(local));
    const bool separate = boxFacesSeparate(ta, ha, tb, hb);
    const int points = exactPoints(ta, ha, tb, hb);
    if (points > 0) ++touching;
    if (separate && points > 0) ++hidden;
  }
  EXPECT_EQ(hidden, 0);
  EXPECT_GT(touching, 5000);
}

}  // namespace
}  // namespace recolab::sim::detail
