// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's contacts: every candidate pair of the robot's boxes with the floor, the arena's boxes
// and each other, fixed when the robot is built (no broadphase), and each step's contact points in one
// manifold per pair: box corners under the floor, ODE's box-box test (Bullet's btBoxBoxDetector) between
// boxes, GJK/EPA where a cylinder is in the pair; found anew every step as ODE finds them for RoboGen
// (EngineParams::freshContacts), or kept in Bullet-style persistent manifolds (physics revision 4).
// Bounding spheres, then boxes' AABBs, cull the pairs before the exact tests. robot_engine_step.cpp turns
// the active manifolds' points into contact and friction rows. Internal to the simulator.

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
    bool touching = false;  // some manifold of the group has points
  };
  std::vector<PairGroup> groups;
  std::uint64_t steps = 0;
  std::vector<Manifold*> active;  // manifolds with points, this step

 private:
  // A box's world pose, centre and AABB, each worked out once per step when first needed.
  const btTransform& boxWorld(Box& box);
  const btVector3& boxCentre(Box& box);
  void boxAabb(Box& box);
  // The points of floor manifold `m` (its box against the floor).
  void floorContacts(Manifold& m);
  // The points of pair manifold `m`: robot box `a` against a box or cylinder of B (ta, tb: the two bodies'
  // poses; the identity for an arena box).
  void pairContacts(Manifold& m, const Box& a, const btTransform& worldB, const btBoxShape& boxB,
                    const btConvexShape& shapeB, bool cylinderB, const btTransform& ta,
                    const btTransform& tb);
};

}  // namespace recolab::sim::detail
