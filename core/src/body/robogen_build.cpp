// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's float build, emulated (robogen_build.hpp). Every step follows RoboGen 8b710b9's source, file by
// file, with the arithmetic of the libraries it calls (OpenSceneGraph 3.6 osg::Vec3f / osg::Quat, ODE 0.16
// in double precision); the comments name the RoboGen function each block stands for. Float variables
// stand for osg::Vec3 (osg::Vec3f) and RoboGen's float constants, double for osg::Quat and ODE's dReal.
// x86-64 without FMA, like RoboGen's build: no contraction may change a rounding here.
//
// The sequence (Robot::init, Scenario::init):
//  1. decodeBody: for every part i in file order, createModel (orientation), initModel (the part's bodies
//     near the origin; fixed sub-bodies merged into composite ODE bodies by Model::fixBodies; hinge joints
//     created there, their frames fixed relative to both bodies), setRootPosition((200 i, 200 i, 200)).
//  2. the root part setRootPosition(0, 0, 0); Robot::reconnect: breadth-first from the root, every
//     connection RobogenUtils::connect(child, 0, parent, slot) (pass 1: the child is rotated about its root
//     and translated from ~200 i m to its parent's slot; every ODE body position rounded to float there).
//  3. Scenario::init: rotateRobot(identity): every part setRootAttitude(identity) (position - root, rotate,
//     + root, all float), then reconnect again (pass 2, near the origin).
//  4. getAABB, translateRobot(0, 0, 0.002 - minZ) (float, part by part).
//  5. optimizePhysics: every connection (pass-2 order) merged into a composite ODE body; every hinge joint
//     on a merged body re-anchored from its body 1 (updateAxisAndAngle, stored as float, reconnect).
// This file holds that sequence; the build's state and the libraries' arithmetic are in
// robogen_build_detail.hpp, the bodies, joints, placement and connect operations in robogen_build_model.cpp,
// the part models (step 1's createModel and initModel) in robogen_build_parts.cpp.

// GCC 12's SLP vectorizer (on at -O2 and -O3) loses float roundings in this build (so robogen_build_model.cpp
// and robogen_build_parts.cpp turn it off too): a float variable set from static_cast<float>(double) was seen
// holding the unrounded double (CompositeBody::init's geom positions), which moved geoms by up to 0.02 um
// against RoboGen; with it off the build is float-exact (0 against geom-precise.txt, robogen_build_test.cpp,
// which guards this).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-slp-vectorize")
#endif
#include "recolab/body/robogen_build.hpp"

#include <algorithm>
#include <deque>
#include <map>

#include "recolab/common/error.hpp"
#include "robogen_build_detail.hpp"

namespace recolab::body {

using namespace detail;

namespace {

// ReCoLab child slot -> RoboGen source slot (robot/robogen.cpp)
int robogenSlot(PartType parent, int slot) {
  static constexpr int kCore[4] = {1, 3, 0, 2}, kBrick[3] = {1, 3, 2};
  if (isCore(parent)) return kCore[slot];
  if (parent == PartType::FixedBrick) return kBrick[slot];
  return 1;
}

}  // namespace

RobogenBuild robogenBuildPoses(const Body& body, std::span<const std::string> partOrder) {
  if (body.model != BodyModel::Robogen) throw Error("robogenBuildPoses: only robogen-model bodies");
  std::vector<const BodyNode*> order = preorder(body);
  if (!partOrder.empty()) {
    std::map<std::string, const BodyNode*> byId;
    for (const BodyNode* n : order) byId[n->id] = n;
    if (partOrder.size() != order.size())
      throw Error("robogenBuildPoses: part order does not list every part");
    std::vector<const BodyNode*> o;
    for (const std::string& id : partOrder) {
      auto it = byId.find(id);
      if (it == byId.end()) throw Error("robogenBuildPoses: unknown part '" + id + "' in the part order");
      o.push_back(it->second);
    }
    order = o;
  }
  Builder b;
  std::map<const BodyNode*, int> index;
  // 1. Robot::decodeBody
  float x = 0, y = 0;
  const float z = 200, spacing = 200;
  for (const BodyNode* n : order) {
    index[n] = static_cast<int>(b.parts.size());
    b.parts.push_back(b.makePart(*n));
    b.setRootPosition(b.parts.back(), {x, y, z});
    x += spacing;
    y += spacing;
  }
  Part& root = b.parts[static_cast<std::size_t>(index.at(&body.root))];
  b.setRootPosition(root, {0, 0, 0});
  // the breadth-first tree edges from the root: (child, parent, RoboGen slot of the parent)
  struct Edge {
    int child, parent, slot;
  };
  std::vector<Edge> edges;
  std::deque<const BodyNode*> queue{&body.root};
  while (!queue.empty()) {
    const BodyNode* n = queue.front();
    queue.pop_front();
    for (const BodyNode& c : n->children) {
      edges.push_back({index.at(&c), index.at(n), robogenSlot(n->type, c.parentSlot)});
      queue.push_back(&c);
    }
  }
  auto reconnect = [&] {
    for (const Edge& e : edges)
      b.connect(b.parts[static_cast<std::size_t>(e.child)], 0, b.parts[static_cast<std::size_t>(e.parent)],
                e.slot);
  };
  reconnect();  // pass 1
  // 2. Scenario::init: rotateRobot(azimuth 0), reconnect (pass 2)
  const Quat roboRot = makeRotate(static_cast<double>(inDegreesF(0.0f)), 0, 0, 1);
  for (const Part& p : b.parts) b.setRootAttitude(p, roboRot);
  reconnect();
  // 3. getAABB, translateRobot to (start x, start y, terrain height + 2 mm - minZ)
  double minZ = 100000000;
  for (int g = 0; g < static_cast<int>(b.geoms.size()); ++g) minZ = std::min(minZ, b.minZ(g));
  const float terrainHeight = 0;
  const V3f translation{0.0f, 0.0f, static_cast<float>(terrainHeight + mm(2) - minZ)};
  for (const Part& p : b.parts) b.setRootPosition(p, b.rootPosition(p) + translation);
  // 4. optimizePhysics: every connection (pass-2 order) becomes a composite body
  for (const Edge& e : edges) {
    const Part& a = b.parts[static_cast<std::size_t>(e.child)];
    const Part& p = b.parts[static_cast<std::size_t>(e.parent)];
    b.fixBodies({b.slotNode(a, 0), b.slotNode(p, e.slot)}, true);
  }

  RobogenBuild out;
  std::map<int, int> liveIndex;
  for (int i = 0; i < static_cast<int>(b.bodies.size()); ++i) {
    if (!b.bodies[static_cast<std::size_t>(i)].alive) continue;
    liveIndex[i] = static_cast<int>(out.odeBodies.size());
    const OdeBody& ob = b.bodies[static_cast<std::size_t>(i)];
    out.odeBodies.push_back({ob.p, {ob.q[1], ob.q[2], ob.q[3], ob.q[0]}});
  }
  for (const Part& p : b.parts) {
    for (std::size_t k = 0; k < p.nodes.size(); ++k) {
      const Node& n = b.nodes[static_cast<std::size_t>(p.nodes[k])];
      const OdeGeom& g = b.geoms[static_cast<std::size_t>(n.geom)];
      const Quat q = qFromR(b.geomR(n.geom));
      RobogenGeom rg;
      rg.partId = p.id;
      rg.index = static_cast<int>(k);
      rg.pose = {b.geomPos(n.geom), {q.x, q.y, q.z, q.w}};
      rg.odeBody = liveIndex.at(g.body);
      rg.box = g.box;
      rg.size = g.size;
      rg.mass = g.mass;
      out.geoms.push_back(rg);
    }
  }
  for (const Hinge& h : b.hinges) {
    RobogenHinge rh;
    rh.partId = h.part;
    rh.body1 = liveIndex.at(h.b1);
    rh.body2 = liveIndex.at(h.b2);
    const OdeBody &b1 = b.bodies[static_cast<std::size_t>(h.b1)],
                  &b2 = b.bodies[static_cast<std::size_t>(h.b2)];
    rh.anchor1 = mul0(b1.R, h.anchor1);
    rh.anchor2 = mul0(b2.R, h.anchor2);
    for (int i = 0; i < 3; ++i) {
      rh.anchor1[static_cast<std::size_t>(i)] += b1.p[static_cast<std::size_t>(i)];
      rh.anchor2[static_cast<std::size_t>(i)] += b2.p[static_cast<std::size_t>(i)];
    }
    rh.axis1 = mul0(b1.R, h.axis1);
    rh.axis2 = mul0(b2.R, h.axis2);
    out.hinges.push_back(rh);
  }
  return out;
}

bool robogenBuildEmulated(const Body& body) {
  if (body.model != BodyModel::Robogen) return false;
  for (const BodyNode* n : preorder(body)) {
    switch (n->type) {
      case PartType::Core:
      case PartType::CoreNoImu:
      case PartType::FixedBrick:
      case PartType::ParametricJoint:
      case PartType::ActiveHinge:
      case PartType::PassiveHinge:
      case PartType::LightSensor:
      case PartType::IrSensor:
        break;
      default:
        return false;
    }
  }
  return true;
}

std::vector<std::string> robogenPartOrder(const Body& body) {
  if (listsEveryPart(body, body.robogenPartOrder)) return body.robogenPartOrder;
  std::vector<std::string> order;
  for (const BodyNode* n : preorder(body)) order.push_back(n->id);
  return order;
}

}  // namespace recolab::body