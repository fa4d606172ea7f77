// SPDX-License-Identifier: GPL-3.0-or-later
#include "robot_contacts.hpp"

#include <BulletCollision/CollisionDispatch/btBoxBoxDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>

#include "floor_contact.hpp"

namespace recolab::sim::detail {

namespace {

// Which of four points a fifth replaces: keep the deepest, and of the rest replace the one whose
// removal leaves the largest area (Bullet's sortCachedPoints with its three-point area measure).
inline int replacement(const Manifold& m, const Point& p) {
  int deepest = -1;
  btScalar depth = p.distance;
  for (int i = 0; i < kMaxPoints; ++i) {
    if (m.points[i].distance < depth) {
      depth = m.points[i].distance;
      deepest = i;
    }
  }
  const btVector3* q[kMaxPoints] = {&m.points[0].localA, &m.points[1].localA, &m.points[2].localA,
                                    &m.points[3].localA};
  // For each candidate: the new point against one remaining point, times the other two's diagonal.
  constexpr int kPick[kMaxPoints][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  int best = 0;
  btScalar bestArea = -1;
  for (int i = 0; i < kMaxPoints; ++i) {
    if (i == deepest) continue;
    const btVector3 a = p.localA - *q[kPick[i][0]];
    const btVector3 b = *q[kPick[i][2]] - *q[kPick[i][1]];
    const btScalar area = a.cross(b).length2();
    if (area > bestArea) {
      bestArea = area;
      best = i;
    }
  }
  return best;
}

// Puts a point found this step into its manifold: it replaces the nearest point the pair already has
// within the breaking threshold (by position on the robot box), keeping that point's impulse for warm
// starting, as a Bullet manifold does; else it is added, or replaces one of four (replacement()).
inline void insert(Manifold& m, Point p) {
  int nearest = -1;
  btScalar best = m.threshold * m.threshold;
  for (int i = 0; i < m.count; ++i) {
    const btScalar d2 = (m.points[i].localA - p.localA).length2();
    if (d2 < best) {
      best = d2;
      nearest = i;
    }
  }
  if (nearest >= 0) {
    p.impulse = m.points[nearest].impulse;
    m.points[nearest] = p;
  } else if (m.count < kMaxPoints) {
    m.points[m.count++] = p;
  } else {
    m.points[replacement(m, p)] = p;
  }
}

// Adds a point found this step (normal on B, point on B, signed distance), matched to a point the pair
// already has by its position on the robot box, as a Bullet manifold does: a match keeps its impulse.
// `fresh`: RoboGen's points found anew (penetrating ones only, appended; freshPairContacts()).
inline void addPoint(Manifold& m, const btTransform& ta, const btTransform& tb, const btVector3& normalOnB,
                     const btVector3& pointOnB, btScalar distance, bool fresh) {
  if (distance > (fresh ? btScalar(0) : m.threshold)) return;
  const btVector3 pointOnA = pointOnB + normalOnB * distance;
  Point p;
  p.localA = ta.invXform(pointOnA);
  p.localB = tb.invXform(pointOnB);
  p.normal = normalOnB;
  p.worldA = pointOnA;
  p.worldB = pointOnB;
  p.distance = distance;
  if (fresh && m.count < kMaxPoints)
    m.points[m.count++] = p;
  else
    insert(m, p);
}

// Recomputes every point's world positions and distance from its two local points; drops those more
// than the breaking threshold apart along the normal or drifted as far across it.
inline void refresh(Manifold& m, const btTransform& ta, const btTransform& tb) {
  const btScalar limit = m.threshold;
  for (int i = m.count - 1; i >= 0; --i) {
    Point& p = m.points[i];
    p.worldA = ta(p.localA);
    p.worldB = tb(p.localB);
    p.distance = (p.worldA - p.worldB).dot(p.normal);
  }
  for (int i = m.count - 1; i >= 0; --i) {
    const Point& p = m.points[i];
    if (p.distance > limit) {
      m.remove(i);
      continue;
    }
    const btVector3 drift = p.worldB - (p.worldA - p.normal * p.distance);
    if (drift.length2() > limit * limit) m.remove(i);
  }
}

// Warm starting of points found anew: each takes the impulse of the nearest of last step's points `old`
// within the breaking threshold, nearest on body A (`inWorld` false) or in the world.
inline void inheritImpulses(Manifold& m, const Point* old, int oldCount, bool inWorld) {
  for (int i = 0; i < m.count; ++i) {
    Point& p = m.points[i];
    btScalar best = m.threshold * m.threshold;
    for (int k = 0; k < oldCount; ++k) {
      const btScalar d2 =
          inWorld ? (old[k].worldA - p.worldA).length2() : (old[k].localA - p.localA).length2();
      if (d2 < best) {
        best = d2;
        p.impulse = old[k].impulse;
      }
    }
  }
}

// RoboGen's floor contacts (ODE's box-plane test, found anew every step): the corners at or below the
// floor, the deepest four if there are more. A point keeps the impulse its corner had last step, to
// start the iterations from (the converged solution does not depend on it).
inline void freshFloorContacts(Manifold& m, const Box& box, const btTransform& ta, btScalar centre,
                               btScalar dx, btScalar dy, btScalar dz) {
  Point old[kMaxPoints];
  const int oldCount = m.count;
  for (int i = 0; i < oldCount; ++i) old[i] = m.points[i];
  int corners[8];
  btScalar depth[8];
  int found = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const btScalar sx = (corner & 1) ? 1 : -1, sy = (corner & 2) ? 1 : -1, sz = (corner & 4) ? 1 : -1;
    const btScalar distance = centre + sx * dx + sy * dy + sz * dz;
    if (distance > 0) continue;
    int at = found++;
    for (; at > 0 && depth[at - 1] > distance; --at) {
      depth[at] = depth[at - 1];
      corners[at] = corners[at - 1];
    }
    depth[at] = distance;
    corners[at] = corner;
  }
  m.count = 0;
  for (int i = 0; i < found && i < kMaxPoints; ++i) {
    Point p;
    p.localA = box.corners[corners[i]];
    p.worldA = ta(p.localA);
    p.distance = depth[i];
    p.worldB.setValue(p.worldA.x(), p.worldA.y(), p.worldA.z() - depth[i]);
    p.localB = p.worldB;
    p.normal.setValue(0, 0, 1);
    for (int k = 0; k < oldCount; ++k)
      if (old[k].localA == p.localA) p.impulse = old[k].impulse;
    m.points[m.count++] = p;
  }
}

// A cylinder's floor points (ODE's cylinder-plane test, floor_contact.cpp), found anew every step with
// either contact model; each keeps the impulse of the nearest point of last step's.
inline void cylinderFloorContacts(Manifold& m, const Box& box, const btTransform& ta) {
  const btTransform world = ta * box.local;
  btVector3 points[4];
  btScalar distances[4];
  const int n = cylinderFloorPoints(world.getOrigin(), world.getBasis().getColumn(0), box.half.x(),
                                    box.half.y(), btVector3(0, 0, 1), 0, points, distances);
  Point old[kMaxPoints];
  const int oldCount = m.count;
  for (int i = 0; i < oldCount; ++i) old[i] = m.points[i];
  m.count = 0;
  for (int i = 0; i < n && i < kMaxPoints; ++i) {
    Point p;
    p.worldA = points[i];
    p.localA = ta.invXform(points[i]);
    p.distance = distances[i];
    p.worldB.setValue(points[i].x(), points[i].y(), points[i].z() - distances[i]);
    p.localB = p.worldB;
    p.normal.setValue(0, 0, 1);
    m.points[m.count++] = p;
  }
  inheritImpulses(m, old, oldCount, true);  // a rolling wheel's point stays put in the world, not on it
}

struct Collector final : btDiscreteCollisionDetectorInterface::Result {
  Manifold* manifold = nullptr;
  bool fresh = false;
  const btTransform* ta = nullptr;
  const btTransform* tb = nullptr;
  void setShapeIdentifiersA(int, int) override {}
  void setShapeIdentifiersB(int, int) override {}
  void addContactPoint(const btVector3& normalOnB, const btVector3& pointOnB, btScalar depth) override {
    addPoint(*manifold, *ta, *tb, normalOnB, pointOnB, depth, fresh);
  }
};

// Points of `detector` for the pair, found anew this step: penetrating ones only (`dropSeparated`: the
// detector also reports the closest points of separated shapes), each warm-started from the nearest of
// last step's points (on A, or in the world for a rolling cylinder).
template <class Detector>
void freshPairContacts(Manifold& m, Detector& detector,
                       const btDiscreteCollisionDetectorInterface::ClosestPointInput& input, Collector& out,
                       bool dropSeparated, bool inWorld) {
  Point old[kMaxPoints];
  const int oldCount = m.count;
  for (int i = 0; i < oldCount; ++i) old[i] = m.points[i];
  m.clear();
  out.fresh = true;
  detector.getClosestPoints(input, out, nullptr);
  if (dropSeparated) {
    for (int i = m.count - 1; i >= 0; --i)
      if (m.points[i].distance > 0) m.remove(i);
  }
  inheritImpulses(m, old, oldCount, inWorld);
}

inline bool overlap(const btVector3& a0, const btVector3& a1, const btVector3& b0, const btVector3& b1) {
  return a0.x() <= b1.x() && b0.x() <= a1.x() && a0.y() <= b1.y() && b0.y() <= a1.y() && a0.z() <= b1.z() &&
         b0.z() <= a1.z();
}

}  // namespace

bool boxFacesSeparate(const btTransform& ta, const btVector3& ha, const btTransform& tb,
                      const btVector3& hb) {
  constexpr btScalar kFaceSlack = 1e-5f;
  const btVector3 p = tb.getOrigin() - ta.getOrigin();
  const btVector3 size = ta.getOrigin().absolute() + tb.getOrigin().absolute() + ha + hb;
  const btScalar slack = kFaceSlack * (1 + size.x() + size.y() + size.z());
  const btMatrix3x3& ra = ta.getBasis();
  const btMatrix3x3& rb = tb.getBasis();
  // q[i][j] = |column i of A's basis · column j of B's|
  btScalar q[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      q[i][j] = btFabs(ra[0][i] * rb[0][j] + ra[1][i] * rb[1][j] + ra[2][i] * rb[2][j]);
  for (int i = 0; i < 3; ++i) {
    const btScalar d = btFabs(p.x() * ra[0][i] + p.y() * ra[1][i] + p.z() * ra[2][i]);
    if (d - (ha[i] + hb[0] * q[i][0] + hb[1] * q[i][1] + hb[2] * q[i][2]) > slack) return true;
  }
  for (int j = 0; j < 3; ++j) {
    const btScalar d = btFabs(p.x() * rb[0][j] + p.y() * rb[1][j] + p.z() * rb[2][j]);
    if (d - (hb[j] + ha[0] * q[0][j] + ha[1] * q[1][j] + ha[2] * q[2][j]) > slack) return true;
  }
  return false;
}

// The floor: a box's corners below z = 0 (see floor_contact.cpp for the same test in Bullet's world).
inline const btTransform& Contacts::boxWorld(Box& box) {
  if (box.worldStep != steps) {
    box.world = bodies[static_cast<std::size_t>(box.body)].pose * box.local;
    box.worldStep = steps;
  }
  return box.world;
}

inline void Contacts::boxAabb(Box& box) {
  if (box.aabbStep != steps) {
    detail::boxAabb(boxWorld(box), box.half, box.aabbMin, box.aabbMax);
    box.aabbStep = steps;
  }
}

// Inlined into collide(), its one caller, as when both were one function.
[[gnu::always_inline]] inline void Contacts::floorContacts(Manifold& m) {
  Box& box = *boxes[static_cast<std::size_t>(m.box)];
  const btTransform& ta = bodies[static_cast<std::size_t>(box.body)].pose;
  // Height of the box centre and its half-extent along the floor normal, from the bottom row of its
  // rotation, before its whole pose is needed.
  const btVector3 row = ta.getBasis().getRow(2);
  const btScalar centre = ta.getOrigin().z() + row.dot(box.local.getOrigin());
  if (m.count == 0 && centre - box.radius > kQuickTestMargin) return;  // its bounding sphere is clear
  const btMatrix3x3& local = box.local.getBasis();
  const btVector3& h = box.half;
  const btScalar dx = row.dot(local.getColumn(0)) * h.x(), dy = row.dot(local.getColumn(1)) * h.y(),
                 dz = row.dot(local.getColumn(2)) * h.z();
  const btScalar reach = btFabs(dx) + btFabs(dy) + btFabs(dz);
  if (m.count == 0 && centre - reach > kQuickTestMargin) return;
  if (centre - reach > m.threshold) {
    m.clear();
    return;
  }
  if (box.cylinder) {
    cylinderFloorContacts(m, box, ta);
    return;
  }
  if (params.freshContacts) {
    freshFloorContacts(m, box, ta, centre, dx, dy, dz);
    return;
  }
  // Corners below the floor, with their feet on the floor as the points on B. A new point replaces the
  // nearest the box already has within the breaking threshold (on the box), as in a Bullet manifold.
  for (int corner = 0; corner < 8; ++corner) {
    const btScalar sx = (corner & 1) ? 1 : -1, sy = (corner & 2) ? 1 : -1, sz = (corner & 4) ? 1 : -1;
    const btScalar distance = centre + sx * dx + sy * dy + sz * dz;
    if (distance > 0) continue;
    Point p;
    p.localA = box.corners[corner];
    p.worldA = ta(p.localA);
    p.distance = distance;
    p.worldB.setValue(p.worldA.x(), p.worldA.y(), p.worldA.z() - distance);
    p.localB = p.worldB;
    p.normal.setValue(0, 0, 1);
    p.fresh = true;
    insert(m, p);
  }
  // Refresh (as refresh() with the floor's normal and fixed points on B).
  const btScalar limit = m.threshold;
  for (int i = m.count - 1; i >= 0; --i) {
    Point& p = m.points[i];
    if (p.fresh) {  // just found: current, on the floor's normal through it, so kept
      p.fresh = false;
      continue;
    }
    p.worldA = ta(p.localA);
    p.distance = p.worldA.z() - p.worldB.z();
    const btScalar ex = p.worldB.x() - p.worldA.x(), ey = p.worldB.y() - p.worldA.y();
    if (p.distance > limit || ex * ex + ey * ey > limit * limit) m.remove(i);
  }
}

// A robot box, or a robot cylinder, against an arena box or another robot box or cylinder: Bullet's
// box-box test for two boxes (persistent, or RoboGen's found-anew contacts: ODE's dBoxBox, of which
// btBoxBoxDetector is a port), its GJK/EPA test when a cylinder is in the pair (one point a step, found
// anew).
inline void Contacts::pairContacts(Manifold& m, const Box& a, const btTransform& worldB,
                                   const btVector3& halfB, const btBoxShape& boxB,
                                   const btConvexShape& shapeB, bool cylinderB, const btTransform& ta,
                                   const btTransform& tb) {
  if (!a.cylinder && !cylinderB && boxFacesSeparate(a.world, a.half, worldB, halfB)) {
    // No new point, as the box-box test would find.
    if (params.freshContacts)
      m.clear();
    else
      refresh(m, ta, tb);
    return;
  }
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = a.world;
  input.m_transformB = worldB;
  Collector out;
  out.manifold = &m;
  out.ta = &ta;
  out.tb = &tb;
  if (a.cylinder || cylinderB) {
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector detector(&a.convex(), &shapeB, &simplex, &epa);
    freshPairContacts(m, detector, input, out, true, true);
    return;
  }
  btBoxBoxDetector detector(&a.shape, &boxB);
  if (params.freshContacts) {
    freshPairContacts(m, detector, input, out, false, false);
    return;
  }
  detector.getClosestPoints(input, out, nullptr);
  refresh(m, ta, tb);
}

void Contacts::build(const std::vector<Joint>& joints) {
  const EngineParams& p = params;
  auto threshold = [&](int box) {
    return bodies[static_cast<std::size_t>(boxes[static_cast<std::size_t>(box)]->body)].threshold;
  };
  // Candidate pairs, fixed for the robot's life.
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    Manifold m;
    m.box = static_cast<int>(i);
    m.friction = p.floorFriction;
    m.threshold = threshold(m.box);
    floorManifolds.push_back(m);
  }
  auto hinged = [&](int a, int b) {
    return std::any_of(joints.begin(), joints.end(),
                       [&](const Joint& j) { return (j.a == a && j.b == b) || (j.a == b && j.b == a); });
  };
  const int nb = static_cast<int>(bodies.size());
  for (int a = 0; a < nb; ++a) {
    const Body& ba = bodies[static_cast<std::size_t>(a)];
    for (std::size_t sIdx = 0; sIdx < arenaBoxes.size(); ++sIdx) {
      PairGroup g;
      g.bodyA = a;
      g.arenaBox = static_cast<int>(sIdx);
      g.first = static_cast<int>(pairManifolds.size());
      for (int i = ba.firstBox; i < ba.firstBox + ba.boxCount; ++i) {
        Manifold m;
        m.box = i;
        m.arenaBox = g.arenaBox;
        m.friction = p.floorFriction;
        m.threshold = threshold(i);
        pairManifolds.push_back(m);
      }
      g.count = static_cast<int>(pairManifolds.size()) - g.first;
      groups.push_back(g);
    }
    for (int b = a + 1; b < nb && p.selfCollision; ++b) {
      if (!p.robogenContacts && hinged(a, b)) continue;
      const Body& bb = bodies[static_cast<std::size_t>(b)];
      PairGroup g;
      g.bodyA = a;
      g.bodyB = b;
      g.first = static_cast<int>(pairManifolds.size());
      for (int i = ba.firstBox; i < ba.firstBox + ba.boxCount; ++i) {
        const std::size_t row = pairManifolds.size();
        for (int k = bb.firstBox; k < bb.firstBox + bb.boxCount; ++k) {
          if (p.robogenContacts &&
              boxes[static_cast<std::size_t>(i)]->part == boxes[static_cast<std::size_t>(k)]->part)
            continue;
          Manifold m;
          m.box = i;
          m.other = k;
          m.friction = p.robotFriction;
          m.threshold = btMin(threshold(i), threshold(k));
          pairManifolds.push_back(m);
        }
        // Boxes of one part are left out, so a row can be shorter than B's boxes.
        for (std::size_t k = row; k < pairManifolds.size(); ++k)
          pairManifolds[k].rowEnd = static_cast<int>(pairManifolds.size());
      }
      g.count = static_cast<int>(pairManifolds.size()) - g.first;
      g.firstRow = static_cast<int>(rows.size());
      for (int i = g.first; i < g.first + g.count;) {
        Row r;
        r.box = pairManifolds[static_cast<std::size_t>(i)].box;
        r.first = i;
        r.end = pairManifolds[static_cast<std::size_t>(i)].rowEnd;
        const btScalar reach = boxes[static_cast<std::size_t>(r.box)]->radius + bb.radius;
        r.reach2 = reach * reach;
        rows.push_back(r);
        i = r.end;
      }
      g.rowCount = static_cast<int>(rows.size()) - g.firstRow;
      groups.push_back(g);
    }
  }
  pairOther.clear();
  pairReach2.clear();
  for (const Manifold& m : pairManifolds) {
    pairOther.push_back(m.other);
    const btScalar ra = boxes[static_cast<std::size_t>(m.box)]->radius;
    const btScalar r = m.other >= 0 ? ra + boxes[static_cast<std::size_t>(m.other)]->radius : ra;
    pairReach2.push_back(r * r);
  }
  centres.assign(boxes.size(), btVector3(0, 0, 0));
}

void Contacts::collide() {
  ++steps;
  active.clear();
  for (const Body& b : bodies) {
    // A body whose bounding sphere is clear of the floor, with no floor points to keep, has nothing to do.
    bool keep = false;
    for (int i = b.firstBox; i < b.firstBox + b.boxCount; ++i)
      keep |= floorManifolds[static_cast<std::size_t>(i)].count > 0;
    if (!keep && b.pose.getOrigin().z() - b.radius > kQuickTestMargin) continue;
    for (int i = b.firstBox; i < b.firstBox + b.boxCount; ++i) {
      Manifold& m = floorManifolds[static_cast<std::size_t>(i)];
      floorContacts(m);
      if (m.count) active.push_back(&m);
    }
  }
  if (groups.empty()) return;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& box = *boxes[i];
    centres[i] = bodies[static_cast<std::size_t>(box.body)].pose(box.local.getOrigin());
  }
  // The culling's arrays, read through pointers the manifolds' stores cannot be taken to change.
  const btVector3* const centre = centres.data();
  const int* const others = pairOther.data();
  const btScalar* const reach2 = pairReach2.data();
  Manifold* const manifolds = pairManifolds.data();
  for (PairGroup& g : groups) {
    const Body& ba = bodies[static_cast<std::size_t>(g.bodyA)];
    // Bounding spheres first; then the boxes' AABBs. A group that had no points last step has none to
    // clear when its pairs are culled.
    const bool had = g.touching;
    bool near;
    if (g.bodyB >= 0) {
      const Body& bb = bodies[static_cast<std::size_t>(g.bodyB)];
      const btScalar r = ba.radius + bb.radius;
      near = (ba.pose.getOrigin() - bb.pose.getOrigin()).length2() <= r * r;
    } else {
      const ArenaBox& sb = *arenaBoxes[static_cast<std::size_t>(g.arenaBox)];
      const btVector3& c = ba.pose.getOrigin();
      btVector3 closest = c;
      closest.setMax(sb.aabbMin);
      closest.setMin(sb.aabbMax);
      near = (closest - c).length2() <= ba.radius * ba.radius;
    }
    if (!near) {
      if (had) {
        for (int i = g.first; i < g.first + g.count; ++i) manifolds[i].clear();
        g.touching = false;
      }
      continue;
    }
    bool touching = false;
    if (g.bodyB >= 0) {
      const Body& bb = bodies[static_cast<std::size_t>(g.bodyB)];
      const btVector3& cb = bb.pose.getOrigin();
      for (int r = g.firstRow; r < g.firstRow + g.rowCount; ++r) {
        const Row& row = rows[static_cast<std::size_t>(r)];
        const btVector3& ca = centre[row.box];
        // A box of A that does not reach B's bounding sphere skips its whole row of B's boxes.
        if ((ca - cb).length2() > row.reach2) {
          if (had)
            for (int i = row.first; i < row.end; ++i) manifolds[i].clear();
          continue;
        }
        for (int i = row.first; i < row.end; ++i) {
          // Bounding spheres, then bounding boxes, then the exact test.
          const int other = others[i];
          if ((ca - centre[other]).length2() > reach2[i]) {
            if (had) manifolds[i].clear();
            continue;
          }
          Manifold& m = manifolds[i];
          Box& a = *boxes[static_cast<std::size_t>(row.box)];
          Box& b = *boxes[static_cast<std::size_t>(other)];
          boxAabb(a);
          boxAabb(b);
          if (!overlap(a.aabbMin, a.aabbMax, b.aabbMin, b.aabbMax)) {
            m.clear();
            continue;
          }
          pairContacts(m, a, b.world, b.half, b.shape, b.convex(), b.cylinder, ba.pose, bb.pose);
          if (m.count) {
            active.push_back(&m);
            touching = true;
          }
        }
      }
    } else {
      const ArenaBox& sb = *arenaBoxes[static_cast<std::size_t>(g.arenaBox)];
      for (int i = g.first; i < g.first + g.count; ++i) {
        Manifold& m = manifolds[i];
        Box& a = *boxes[static_cast<std::size_t>(m.box)];
        const btVector3& ca = centre[m.box];
        btVector3 closest = ca;
        closest.setMax(sb.aabbMin);
        closest.setMin(sb.aabbMax);
        if ((closest - ca).length2() > reach2[i]) {
          m.clear();
          continue;
        }
        boxAabb(a);
        if (!overlap(a.aabbMin, a.aabbMax, sb.aabbMin, sb.aabbMax)) {
          m.clear();
          continue;
        }
        pairContacts(m, a, sb.pose, sb.half, sb.shape, sb.shape, false, ba.pose, btTransform::getIdentity());
        if (m.count) {
          active.push_back(&m);
          touching = true;
        }
      }
    }
    g.touching = touching;
  }
}

void Contacts::reset() {
  for (Manifold& m : floorManifolds) m.clear();
  for (Manifold& m : pairManifolds) m.clear();
  for (PairGroup& g : groups) g.touching = false;
}

}  // namespace recolab::sim::detail
