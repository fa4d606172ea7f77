// SPDX-License-Identifier: GPL-3.0-or-later
// RoboGen's float build (robogen_build_detail.hpp): the Builder's operations, each as the RoboGen, ODE or
// OpenSceneGraph function it stands for names it: ODE's bodies and geoms, RoboGen's SimpleBody and
// CompositeBody (Model::fixBodies merging sub-bodies into one ODE body, its hinges re-anchored), hinge
// joints, the Model's root position and attitude, its parts' slots and RobogenUtils::connect.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-slp-vectorize")  // float-exact only without it: see robogen_build.cpp
#endif
#include <algorithm>
#include <cmath>

#include "recolab/common/error.hpp"
#include "robogen_build_detail.hpp"

namespace recolab::body::detail {
namespace {

int modulo(int x, int y) {
  while (x < 0) x += y;
  return x % y;
}

}  // namespace

// -- ODE --
void Builder::bodySetQuaternion(int b, const Quat& q) {  // dBodySetQuaternion (dNormalize4, dQtoR)
  double* o = bodies[b].q;
  o[0] = q.w;
  o[1] = q.x;
  o[2] = q.y;
  o[3] = q.z;
  // dxSafeNormalize4: l = dCalcVectorDot3(a, a) + a[3]^2
  double l = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) + o[3] * o[3];
  if (l > 0) {
    l = 1.0 / std::sqrt(l);
    for (int i = 0; i < 4; ++i) o[i] *= l;
  }
  bodies[b].R = rFromQ(o);
}
D3 Builder::geomPos(int g) const {
  const OdeGeom& G = geoms[g];
  const OdeBody& B = bodies[G.body];
  if (!G.offset) return B.p;
  D3 p = mul0(B.R, G.offP);
  for (int i = 0; i < 3; ++i) p[i] += B.p[i];
  return p;
}
Mat Builder::geomR(int g) const {
  const OdeGeom& G = geoms[g];
  const OdeBody& B = bodies[G.body];
  return G.offset ? mul333(B.R, G.offR) : B.R;
}

// dGeomGetAABB's lower z (dxBox / dxCylinder::computeAABB)
double Builder::minZ(int g) const {
  const Mat R = geomR(g);
  const D3 pos = geomPos(g);
  const OdeGeom& G = geoms[g];
  double zrange;
  if (G.box)
    zrange = 0.5 * (std::fabs(R[8] * G.size[0]) + std::fabs(R[9] * G.size[1]) + std::fabs(R[10] * G.size[2]));
  else
    zrange = std::fabs(R[8] * G.size[0]) + std::fabs(R[9] * G.size[0]) + 0.5 * std::fabs(R[10] * G.size[1]);
  return pos[2] - zrange;
}

// -- SimpleBody / CompositeBody / AbstractBody --
V3f Builder::position(int n) const {
  const D3 p = nodes[n].composite ? bodies[nodes[n].body].p : geomPos(nodes[n].geom);
  return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
}
Quat Builder::attitude(int n) const {
  if (nodes[n].composite) {
    const double* q = bodies[nodes[n].body].q;
    return {q[1], q[2], q[3], q[0]};
  }
  return qFromR(geomR(nodes[n].geom));
}
void Builder::setPosition(int n, V3f p) {
  bodies[nodes[n].body].p = {p.x, p.y, p.z};
  if (!nodes[n].composite) nodes[n].spec = p;
}
void Builder::setAttitude(int n, const Quat& q) {
  bodySetQuaternion(nodes[n].body, q);
}
int Builder::rootOf(int n) const {
  while (nodes[n].parent >= 0) n = nodes[n].parent;
  return n;
}

// Model::addBox / addCylinder: a SimpleBody on a new ODE body.
int Builder::addGeom(float mass, V3f pos, bool box, D3 size, const Quat& att) {
  bodies.push_back({});
  OdeGeom g;
  g.body = static_cast<int>(bodies.size()) - 1;
  g.box = box;
  g.size = size;
  g.mass = mass;
  geoms.push_back(g);
  Node n;
  n.geom = static_cast<int>(geoms.size()) - 1;
  n.body = g.body;
  nodes.push_back(n);
  const int id = static_cast<int>(nodes.size()) - 1;
  setPosition(id, pos);
  setAttitude(id, att);
  return id;
}
int Builder::addBox(float mass, V3f pos, float lx, float ly, float lz) {
  return addGeom(mass, pos, true, {lx, ly, lz});
}
int Builder::addCylinder(float mass, V3f pos, int direction, float radius, float height) {
  Quat rot;
  if (direction == 1)
    rot = makeRotate(kPi * 90.0 / 180.0, 0, 1, 0);  // osg::inDegrees(90.0) (double)
  else if (direction == 2)
    rot = makeRotate(kPi * 90.0 / 180.0, 1, 0, 0);
  return addGeom(mass, pos, false, {radius, height, 0}, rot);
}

// -- Joint (hinge) --
D3 Builder::worldAnchor(const Hinge& h) const {  // dJointGetHingeAnchor
  D3 a = mul0(bodies[h.b1].R, h.anchor1);
  for (int i = 0; i < 3; ++i) a[i] += bodies[h.b1].p[i];
  return a;
}
void Builder::reconnect(Hinge& h) {  // Joint::reconnect: dJointSetHingeAxis, dJointSetHingeAnchor
  h.b1 = nodes[h.a].body;
  h.b2 = nodes[h.b].body;
  const D3 ax = normalize3({h.axis.x, h.axis.y, h.axis.z});
  h.axis1 = mul1(bodies[h.b1].R, ax);
  h.axis2 = mul1(bodies[h.b2].R, ax);
  const D3 an{h.anchor.x, h.anchor.y, h.anchor.z};
  D3 q1, q2;
  for (int i = 0; i < 3; ++i) {
    q1[i] = an[i] - bodies[h.b1].p[i];
    q2[i] = an[i] - bodies[h.b2].p[i];
  }
  h.anchor1 = mul1(bodies[h.b1].R, q1);
  h.anchor2 = mul1(bodies[h.b2].R, q2);
}
void Builder::updateAxisAndAngle(Hinge& h) {
  const D3 an = worldAnchor(h);
  const D3 ax = mul0(bodies[h.b1].R, h.axis1);
  h.anchor = {static_cast<float>(an[0]), static_cast<float>(an[1]), static_cast<float>(an[2])};
  h.axis = {static_cast<float>(ax[0]), static_cast<float>(ax[1]), static_cast<float>(ax[2])};
}
int Builder::attachWithHinge(const std::string& part, int a, int b, V3f axis, V3f anchor) {
  Hinge h;
  h.part = part;
  h.a = a;
  h.b = b;
  h.axis = axis;
  h.anchor = anchor;
  hinges.push_back(h);
  const int id = static_cast<int>(hinges.size()) - 1;
  nodes[a].joints.push_back(id);
  nodes[b].joints.push_back(id);
  reconnect(hinges[id]);
  return id;
}

// -- CompositeBody::init --
void Builder::addSubBody(int composite, int n, bool direct, MassAcc& m, std::map<int, Quat>& rotations,
                         std::set<int>& destroy) {
  if (nodes[n].composite) {
    for (int s : std::vector<int>(nodes[n].sub)) addSubBody(composite, s, false, m, rotations, destroy);
  } else {
    const double sm = geoms[nodes[n].geom].mass;
    // componentMass: dMassSetZero + dMassAdd(mass_) (c = 0), dMassRotate (c stays 0), dMassTranslate
    const V3f cur = position(n);
    rotations[nodes[n].geom] = attitude(n);
    const D3 cc{0.0 + cur.x, 0.0 + cur.y, 0.0 + cur.z};
    const double denom = 1.0 / (m.mass + sm);  // dMassAdd
    for (int i = 0; i < 3; ++i) m.c[i] = (m.c[i] * m.mass + cc[i] * sm) * denom;
    m.mass += sm;
  }
  destroy.insert(nodes[n].body);
  if (direct) {
    nodes[n].parent = composite;
    nodes[composite].sub.push_back(n);
  }
}
void Builder::flatten(int n, std::vector<int>& out) const {
  for (int s : nodes[n].sub) {
    if (nodes[s].composite)
      flatten(s, out);
    else
      out.push_back(s);
  }
}
void Builder::setBodyDeep(int n, int body) {
  for (int s : nodes[n].sub) {
    nodes[s].body = body;
    if (nodes[s].composite) setBodyDeep(s, body);
  }
}
void Builder::fixBodies(const std::vector<int>& subBodies, bool multiModel) {
  std::vector<int> roots;
  for (int s : subBodies) {
    const int r = rootOf(s);
    if (std::find(roots.begin(), roots.end(), r) == roots.end()) roots.push_back(r);
  }
  if (roots.size() < 2) throw Error("robogenBuildPoses: merging a body with itself");
  bodies.push_back({});
  const int body = static_cast<int>(bodies.size()) - 1;
  Node c;
  c.composite = true;
  c.body = body;
  c.multiModel = multiModel;
  nodes.push_back(c);
  const int cn = static_cast<int>(nodes.size()) - 1;
  MassAcc m;
  std::map<int, Quat> rotations;
  std::set<int> destroy;
  for (int r : roots) addSubBody(cn, r, true, m, rotations, destroy);
  std::vector<int> simple;
  flatten(cn, simple);
  for (int s : simple) {
    const V3f cur = position(s);
    nodes[s].spec = cur;
    OdeGeom& g = geoms[nodes[s].geom];
    g.body = body;
    g.offset = true;
    g.offP = {cur.x - m.c[0], cur.y - m.c[1], cur.z - m.c[2]};
    const Quat& r = rotations[nodes[s].geom];
    const double q[4] = {r.w, r.x, r.y, r.z};
    g.offR = rFromQ(q);
  }
  std::vector<int> joints;
  for (int s : simple) joints.insert(joints.end(), nodes[s].joints.begin(), nodes[s].joints.end());
  for (int j : joints) updateAxisAndAngle(hinges[j]);
  setBodyDeep(cn, body);
  for (int b : destroy) bodies[b].alive = false;
  // move the body so that geom 0 is at its specified position
  {
    const V3f spec = nodes[simple[0]].spec;
    const D3 bp = bodies[body].p;
    const D3 pos = geomPos(nodes[simple[0]].geom);
    bodies[body].p = {bp[0] - pos[0] + spec.x, bp[1] - pos[1] + spec.y, bp[2] - pos[2] + spec.z};
  }
  for (int j : joints) reconnect(hinges[j]);
}

// -- Model --
V3f Builder::rootPosition(const Part& p) const {
  return position(p.root);
}
std::vector<int> Builder::bodiesToMove(const Part& p) const {
  std::vector<int> out;
  for (int n : p.nodes) {
    const int r = rootOf(n);
    if (nodes[r].composite && nodes[r].multiModel) continue;
    if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  }
  return out;
}
void Builder::setRootPosition(const Part& p, V3f pos) {
  const V3f translation = pos - rootPosition(p);
  for (int n : bodiesToMove(p)) setPosition(n, position(n) + translation);
}
void Builder::setRootAttitude(const Part& p, const Quat& q) {
  const V3f rootPos = rootPosition(p);
  for (int n : bodiesToMove(p)) {
    const V3f rel = position(n) - rootPos;
    setPosition(n, q * rel);
    setAttitude(n, attitude(n) * q);
  }
  setRootPosition(p, rootPos);
}
void Builder::setOrientationToParentSlot(Part& p, int o) {
  const int delta = o - p.otps;
  p.otps = o;
  p.otr = modulo(p.otr + delta, 4);
}
void Builder::setParentOrientation(Part& p, int o) {
  p.otr = modulo(p.otps + o, 4);
}

// slots (getSlot, getSlotAxis, getSlotPosition, getSlotOrientation of each part model)
int Builder::slotNode(const Part& p, int slot) const {
  return p.kind == Kind::CoreComponent || slot == 0 ? p.root : p.tail;
}
V3f Builder::slotAxis(const Part& p, int slot) const {
  if (p.kind == Kind::CoreComponent) {
    static const V3f axes[4] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
    return attitude(p.root) * axes[slot];
  }
  return attitude(slotNode(p, slot)) * (slot == 0 ? V3f{-1, 0, 0} : V3f{1, 0, 0});
}
V3f Builder::slotOrientation(const Part& p, int slot) const {
  if (p.kind == Kind::CoreComponent) {
    static const V3f tangents[4] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
    return attitude(p.root) * tangents[slot];
  }
  return attitude(slotNode(p, slot)) * V3f{0, 1, 0};
}
V3f Builder::slotPosition(const Part& p, int slot) const {
  if (p.kind == Kind::CoreComponent)
    return rootPosition(p) + slotAxis(p, slot) * (kCoreWidth / 2 - kCoreSlotThickness);
  return position(slotNode(p, slot)) + slotAxis(p, slot) * p.slotHalf;
}
bool Builder::areAxisParallel(V3f a, V3f b) {
  return std::fabs(dot(a, b) - length(a) * length(b)) < 1e-5;  // RobogenUtils::EPSILON_2
}

// RobogenUtils::connect(a, slotA, b, slotB), ENFORCE_PLANAR
void Builder::connect(Part& a, int slotA, Part& b, int slotB) {
  if (b.kind == Kind::CoreComponent) {
    if (b.isCore) setOrientationToParentSlot(b, 0);
    if (slotB == 0)
      setParentOrientation(a, modulo(b.otr + 2, 4));
    else if (slotB == 1)
      setParentOrientation(a, b.otr);
    else
      setParentOrientation(a, modulo(b.otr + 3, 4));
  } else {
    setParentOrientation(a, b.otr);
  }
  if (a.kind == Kind::CoreComponent)
    setOrientationToParentSlot(a, modulo(a.otps + (4 - a.otr), 4));
  else if (a.kind == Kind::Param)
    setOrientationToParentSlot(a, modulo(a.otps + 1 + (4 - a.otr), 4));
  const float orientation = static_cast<float>(90. * a.otps);

  const V3f bSlotAxisInv = -slotAxis(b, slotB);
  const V3f aCenterAxis = slotAxis(a, slotA);
  setRootAttitude(a, makeRotate(aCenterAxis, bSlotAxisInv));

  const V3f aSlotNewPos = slotPosition(b, slotB);
  V3f aSlotPos = slotPosition(a, slotA);
  if (a.kind == Kind::CoreComponent && b.kind == Kind::CoreComponent)
    aSlotPos = aSlotPos + slotAxis(a, slotA) * (2 * kCoreSlotThickness);
  const V3f aTranslation = aSlotNewPos - aSlotPos;
  const V3f aCenter = rootPosition(a);
  setRootPosition(a, aCenter + aTranslation);

  const V3f bSlotOrientation = slotOrientation(b, slotB);
  const V3f aSlotOrientation = slotOrientation(a, slotA);
  const V3f aSlotAxis = slotAxis(a, slotA);
  double angle;
  V3f rotAxis;
  getRotate(makeRotate(aSlotOrientation, bSlotOrientation), angle, rotAxis);
  if (areAxisParallel(aSlotAxis, -rotAxis)) angle *= -1;
  const Quat slotAlignRotation = makeRotate(angle, aSlotAxis);
  if (std::fabs(orientation) > 1e-6)
    setRootAttitude(a, slotAlignRotation * makeRotate(inDegreesF(orientation), aSlotAxis));
  else
    setRootAttitude(a, slotAlignRotation);
}

}  // namespace recolab::body::detail
