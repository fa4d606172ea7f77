// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's contacts: every candidate pair of the robot's boxes with the floor, the arena's boxes
// and each other, fixed when the robot is built (no broadphase), and each step's contact points in one
// manifold per pair: box corners under the floor, ODE's box-box test (Bullet's btBoxBoxDetector) between
// boxes, GJK/EPA where a cylinder is in the pair; found anew every step as ODE finds them for RoboGen
// (EngineParams::freshContacts), or kept in Bullet-style persistent manifolds (physics revision 4).
// Bounding spheres, then boxes' AABBs, then the boxes' face axes cull the pairs before the exact tests.
// robot_engine_step.cpp turns the active manifolds' points into contact and friction rows. Internal to the
// simulator.

#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine_bodies.hpp"
#include "robot_engine.hpp"

namespace recolab::sim::detail {

inline constexpr int kMaxPoints = 4;  // per box pair, as in a Bullet manifold

struct Point {
  btVector3 localA;  // on the robot box's body, body frame
  btVector3 localB;  // on the other side, in its body frame (the world for the floor and arena boxes)
  btVector3 normal;  // world, on B, pointing from B towards A
  btVector3 worldA, worldB;
  float distance = 0;  // signed, negative when penetrating
  float impulse = 0;   // normal impulse of the last step, for warm starting
  bool fresh = false;  // floor points: found this step (its positions are current)
};

// The contact points of one pair: a robot box and the floor, an arena box, or another robot box.
struct Manifold {
  int box = 0;        // robot box (side A)
  int other = -1;     // robot box on side B, or -1
  int arenaBox = -1;  // arena box on side B, or -1 (both -1: the floor)
  float friction = 1;
  float threshold = 0.02f;  // breaking threshold, m (EngineParams::breakingFactor × the body's size)
  int count = 0;
  int rowEnd = 0;  // pair manifolds of two robot bodies: one past the last of box's row (its pairs with B)
  Point points[kMaxPoints];

  void clear() { count = 0; }
  void remove(int i) {
    --count;
    if (i != count) points[i] = points[count];
  }
};

// Whether one of the six face axes of two boxes (world poses, half extents) separates them by more than
// the rounding of ODE's box-box test could take back. That test (btBoxBoxDetector's dBoxBox2) returns no
// point when any of the fifteen axes separates the boxes, so a pair found apart here gets no point from it:
// the test is skipped, with the same result. The slack is `kFaceSlack` times one metre plus the boxes'
// coordinates and half extents: about eighty times single precision's rounding of the test's few
// operations on numbers that large.
bool boxFacesSeparate(const btTransform& ta, const btVector3& ha, const btTransform& tb, const btVector3& hb);

struct Contacts {
  /// `bodies` and `params` are the engine's, referred to for the contacts' life.
  Contacts(const std::vector<Body>& bodies, const EngineParams& params) : bodies(bodies), params(params) {}

  /// The candidate pairs, once `boxes` and `arenaBoxes` are filled and the bodies have their box ranges,
  /// radii and thresholds.
  void build(const std::vector<Joint>& joints);
  /// No contact points (the robot back at its start).
  void reset();
  /// This step's contact points of every pair, from the bodies' current poses; `active` lists the manifolds
  /// that have points.
  void collide();

  const std::vector<Body>& bodies;
  const EngineParams& params;
  std::vector<std::unique_ptr<Box>> boxes;  // btBoxShape is aligned: held by pointer
  std::vector<std::unique_ptr<ArenaBox>> arenaBoxes;
  std::vector<Manifold> floorManifolds;  // one per robot box
  std::vector<Manifold> pairManifolds;   // robot box × arena box, robot box × unhinged robot box
  // The pair manifolds by body: one body against one arena box, or two bodies not hinged together.
  struct PairGroup {
    int bodyA = 0, bodyB = -1, arenaBox = -1;
    int first = 0, count = 0;
    int firstRow = 0, rowCount = 0;  // two robot bodies: its rows in `rows`
    bool touching = false;           // some manifold of the group has points
  };
  std::vector<PairGroup> groups;
  std::uint64_t steps = 0;
  std::vector<Manifold*> active;  // manifolds with points, this step

 private:
  // What the culling of robot box pairs reads, apart from the large manifolds so that a step reads a few
  // contiguous cache lines: the group's boxes of A, each a row of pair manifolds against B's boxes, with
  // the squared reach of its bounding sphere to B's; each pair manifold's box of B and the squared sum of
  // the two boxes' radii; every box's bounding-sphere centre in the world, worked out once a step.
  struct Row {
    int box = 0, first = 0, end = 0;  // robot box of A, its pair manifolds [first, end)
    btScalar reach2 = 0;              // (its radius + B's body radius)²
  };
  std::vector<Row> rows;
  std::vector<int> pairOther;        // parallel to pairManifolds: the robot box of B, or -1
  std::vector<btScalar> pairReach2;  // parallel to pairManifolds: (radius A + radius B)², or radius A²
  std::vector<btVector3> centres;    // parallel to boxes, this step
  // A box's world pose and AABB, each worked out once per step when first needed.
  const btTransform& boxWorld(Box& box);
  void boxAabb(Box& box);
  // The points of floor manifold `m` (its box against the floor).
  void floorContacts(Manifold& m);
  // The points of pair manifold `m`: robot box `a` against a box or cylinder of B (ta, tb: the two bodies'
  // poses; the identity for an arena box).
  void pairContacts(Manifold& m, const Box& a, const btTransform& worldB, const btVector3& halfB,
                    const btBoxShape& boxB, const btConvexShape& shapeB, bool cylinderB,
                    const btTransform& ta, const btTransform& tb);
};

}  // namespace recolab::sim::detail
