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

// GCC 12's SLP vectorizer (on at -O2 and -O3) loses float roundings in this file: a float variable set from
// static_cast<float>(double) was seen holding the unrounded double (CompositeBody::init's geom positions),
// which moved geoms by up to 0.02 um against RoboGen; with it off the build is float-exact (0 against
// geom-precise.txt, robogen_build_test.cpp, which guards this).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-slp-vectorize")
#endif
#include "recolab/body/robogen_build.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>

#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"

namespace recolab::body {
namespace {

// ---- osg::Vec3f, osg::Vec3d, osg::Quat (OpenSceneGraph 3.6 headers and src/osg/Quat.cpp) ----
struct V3f {
  float x = 0, y = 0, z = 0;
};
V3f operator+(V3f a, V3f b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3f operator-(V3f a, V3f b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V3f operator-(V3f a) {
  return {-a.x, -a.y, -a.z};
}
V3f operator*(V3f a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
float dot(V3f a, V3f b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3f cross(V3f a, V3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
float length(V3f a) {
  return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
}

struct V3d {
  double x = 0, y = 0, z = 0;
};
V3d cross(V3d a, V3d b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};
// osg::Quat::operator*: rotation by a, then by b.
Quat operator*(const Quat& a, const Quat& b) {
  return {b.w * a.x + b.x * a.w + b.y * a.z - b.z * a.y, b.w * a.y - b.x * a.z + b.y * a.w + b.z * a.x,
          b.w * a.z + b.x * a.y - b.y * a.x + b.z * a.w, b.w * a.w - b.x * a.x - b.y * a.y - b.z * a.z};
}
// osg::Quat::operator*(const Vec3f&): the nVidia SDK form, in float.
V3f operator*(const Quat& q, V3f v) {
  const V3f qv{static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)};
  V3f uv = cross(qv, v);
  V3f uuv = cross(qv, uv);
  uv = uv * static_cast<float>(2.0f * q.w);
  uuv = uuv * 2.0f;
  return (v + uv) + uuv;
}
Quat makeRotate(double angle, double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  if (len < 0.0000001) return {};
  const double inv = 1.0 / len, c = std::cos(0.5 * angle), s = std::sin(0.5 * angle);
  return {x * s * inv, y * s * inv, z * s * inv, c};
}
Quat makeRotate(double angle, V3f a) {
  return makeRotate(angle, a.x, a.y, a.z);
}
// osg::Quat::makeRotate(const Vec3f& from, const Vec3f& to), via Vec3d.
Quat makeRotate(V3f fromF, V3f toF) {
  V3d from{fromF.x, fromF.y, fromF.z}, to{toF.x, toF.y, toF.z};
  V3d src = from, tgt = to;
  const double fromLen2 = from.x * from.x + from.y * from.y + from.z * from.z;
  double fromLen;
  if ((fromLen2 < 1.0 - 1e-7) || (fromLen2 > 1.0 + 1e-7)) {
    fromLen = std::sqrt(fromLen2);
    src = {src.x / fromLen, src.y / fromLen, src.z / fromLen};
  } else {
    fromLen = 1.0;
  }
  const double toLen2 = to.x * to.x + to.y * to.y + to.z * to.z;
  if ((toLen2 < 1.0 - 1e-7) || (toLen2 > 1.0 + 1e-7)) {
    double toLen;
    if ((toLen2 > fromLen2 - 1e-7) && (toLen2 < fromLen2 + 1e-7))
      toLen = fromLen;
    else
      toLen = std::sqrt(toLen2);
    tgt = {tgt.x / toLen, tgt.y / toLen, tgt.z / toLen};
  }
  const double dotProdPlus1 = 1.0 + (src.x * tgt.x + src.y * tgt.y + src.z * tgt.z);
  Quat q;
  if (dotProdPlus1 < 1e-7) {
    if (std::fabs(src.x) < 0.6) {
      const double norm = std::sqrt(1.0 - src.x * src.x);
      q = {0.0, src.z / norm, -src.y / norm, 0.0};
    } else if (std::fabs(src.y) < 0.6) {
      const double norm = std::sqrt(1.0 - src.y * src.y);
      q = {-src.z / norm, 0.0, src.x / norm, 0.0};
    } else {
      const double norm = std::sqrt(1.0 - src.z * src.z);
      q = {src.y / norm, -src.x / norm, 0.0, 0.0};
    }
  } else {
    const double s = std::sqrt(0.5 * dotProdPlus1);
    const double d = 2.0 * s;
    const V3d tmp = cross(src, V3d{tgt.x / d, tgt.y / d, tgt.z / d});
    q = {tmp.x, tmp.y, tmp.z, s};
  }
  return q;
}
// osg::Quat::getRotate(value_type& angle, Vec3f& vec)
void getRotate(const Quat& q, double& angle, V3f& axis) {
  const double sinhalf = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  angle = 2.0 * std::atan2(sinhalf, q.w);
  if (sinhalf != 0.0)
    axis = {static_cast<float>(q.x / sinhalf), static_cast<float>(q.y / sinhalf),
            static_cast<float>(q.z / sinhalf)};
  else
    axis = {0.0f, 0.0f, 1.0f};
}
constexpr double kPi = 3.14159265358979323846;
float inDegreesF(float a) {
  return a * static_cast<float>(kPi) / 180.0f;
}  // osg::inDegrees(float)

// ---- ODE 0.16, double precision (rotation.cpp, odemath.cpp, ode.cpp, collision_kernel.cpp, joints) ----
using Mat = std::array<double, 12>;  // dMatrix3, row-major with stride 4
Mat rFromQ(const double q[4]) {      // dRfromQ, q = (w, x, y, z)
  Mat R{};
  const double qq1 = 2 * q[1] * q[1], qq2 = 2 * q[2] * q[2], qq3 = 2 * q[3] * q[3];
  R[0] = 1 - qq2 - qq3;
  R[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
  R[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
  R[4] = 2 * (q[1] * q[2] + q[0] * q[3]);
  R[5] = 1 - qq1 - qq3;
  R[6] = 2 * (q[2] * q[3] - q[0] * q[1]);
  R[8] = 2 * (q[1] * q[3] - q[0] * q[2]);
  R[9] = 2 * (q[2] * q[3] + q[0] * q[1]);
  R[10] = 1 - qq1 - qq2;
  return R;
}
Quat qFromR(const Mat& R) {  // dQfromR, returned in osg order
  double q[4];
  const double tr = R[0] + R[5] + R[10];
  double s;
  if (tr >= 0) {
    s = std::sqrt(tr + 1);
    q[0] = 0.5 * s;
    s = 0.5 * (1.0 / s);
    q[1] = (R[9] - R[6]) * s;
    q[2] = (R[2] - R[8]) * s;
    q[3] = (R[4] - R[1]) * s;
  } else {
    int c;
    if (R[5] > R[0])
      c = R[10] > R[5] ? 2 : 1;
    else
      c = R[10] > R[0] ? 2 : 0;
    if (c == 0) {
      s = std::sqrt((R[0] - (R[5] + R[10])) + 1);
      q[1] = 0.5 * s;
      s = 0.5 * (1.0 / s);
      q[2] = (R[1] + R[4]) * s;
      q[3] = (R[8] + R[2]) * s;
      q[0] = (R[9] - R[6]) * s;
    } else if (c == 1) {
      s = std::sqrt((R[5] - (R[10] + R[0])) + 1);
      q[2] = 0.5 * s;
      s = 0.5 * (1.0 / s);
      q[3] = (R[6] + R[9]) * s;
      q[1] = (R[1] + R[4]) * s;
      q[0] = (R[2] - R[8]) * s;
    } else {
      s = std::sqrt((R[10] - (R[0] + R[5])) + 1);
      q[3] = 0.5 * s;
      s = 0.5 * (1.0 / s);
      q[1] = (R[8] + R[2]) * s;
      q[2] = (R[6] + R[9]) * s;
      q[0] = (R[4] - R[1]) * s;
    }
  }
  return {q[1], q[2], q[3], q[0]};
}
using D3 = std::array<double, 3>;
D3 mul0(const Mat& R, const D3& v) {  // dMultiply0_331: R v
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[4] * v[0] + R[5] * v[1] + R[6] * v[2],
          R[8] * v[0] + R[9] * v[1] + R[10] * v[2]};
}
D3 mul1(const Mat& R, const D3& v) {  // dMultiply1_331: R^T v
  return {R[0] * v[0] + R[4] * v[1] + R[8] * v[2], R[1] * v[0] + R[5] * v[1] + R[9] * v[2],
          R[2] * v[0] + R[6] * v[1] + R[10] * v[2]};
}
Mat mul333(const Mat& A, const Mat& B) {  // dMultiply0_333
  Mat C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      C[i * 4 + j] = A[i * 4] * B[j] + A[i * 4 + 1] * B[4 + j] + A[i * 4 + 2] * B[8 + j];
  return C;
}
D3 normalize3(D3 a) {  // dxSafeNormalize3
  const double aa[3] = {std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])};
  int idx;
  if (aa[1] > aa[0])
    idx = aa[2] > aa[1] ? 2 : 1;
  else
    idx = aa[2] > aa[0] ? 2 : 0;
  if (aa[idx] == 0.0) return {1, 0, 0};
  for (double& v : a) v /= aa[idx];
  const double l = 1.0 / std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& v : a) v *= l;
  return a;
}

struct OdeBody {
  D3 p{};
  double q[4] = {1, 0, 0, 0};  // w, x, y, z
  Mat R = rFromQ(q);
  bool alive = true;
};
struct OdeGeom {
  int body = 0;
  bool offset = false;
  D3 offP{};
  Mat offR{};
  bool box = true;
  D3 size{};  // box lengths, or radius, length
  double mass = 0;
};

// ---- RoboGen's bodies: SimpleBody (one geom) and CompositeBody ----
struct Node {
  bool composite = false;
  int geom = -1;  // simple
  int body = 0;   // its ODE body (getBody())
  int parent = -1;
  bool multiModel = false;
  std::vector<int> sub;     // composite: direct sub bodies
  std::vector<int> joints;  // simple: hinge joints attached
  V3f spec{};               // specifiedPosition_
};
struct Hinge {
  std::string part;
  int a = 0, b = 0;  // simple nodes
  V3f anchor{}, axis{};
  int b1 = 0, b2 = 0;
  D3 anchor1{}, anchor2{}, axis1{}, axis2{};  // body-local, as ODE stores them
};

// RoboGen's constants (float, as declared in the part models).
constexpr double mm(double x) {
  return x / 1000.0;
}  // inMm / inGrams
const float kCoreMass = static_cast<float>(mm(10.2 + 34.3)), kBrickMass = static_cast<float>(mm(10.2));
const float kCoreHeight = static_cast<float>(mm(35.5)), kCoreWidth = static_cast<float>(mm(41));
const float kCoreSlotThickness = static_cast<float>(mm(1.5));
// ActiveHingeModel
const float kAhMassServo = static_cast<float>(mm(13)), kAhMassSlot = static_cast<float>(mm(2)),
            kAhMassFrame = static_cast<float>(mm(1)), kAhSlotWidth = static_cast<float>(mm(34)),
            kAhSlotThickness = static_cast<float>(mm(1.5)), kAhFrameLength = static_cast<float>(mm(20.5)),
            kAhFrameHeight = static_cast<float>(mm(13.0)), kAhFrameWidth = static_cast<float>(mm(36)),
            kAhFrameRotOffset = static_cast<float>(mm(14)), kAhServoLength = static_cast<float>(mm(27.5)),
            kAhServoHeight = static_cast<float>(mm(16.25)), kAhServoWidth = static_cast<float>(mm(36.5)),
            kAhServoRotOffset = static_cast<float>(mm(21.5)), kAhServoPosOffset = static_cast<float>(mm(0.5));
// HingeModel
const float kHMassSlot = static_cast<float>(mm(2)), kHMassFrame = static_cast<float>(mm(1)),
            kHSlotWidth = static_cast<float>(mm(34)), kHSlotThickness = static_cast<float>(mm(1.5)),
            kHConnLength = static_cast<float>(mm(20.5)), kHConnHeight = static_cast<float>(mm(20)),
            kHConnThickness = static_cast<float>(mm(2)), kHConnRotOffset = static_cast<float>(mm(18.5));
// ParametricBrickModel
const float kPMassSlot = static_cast<float>(mm(1)), kPMassPerM = static_cast<float>(mm(1.37) * 100.),
            kPSlotWidth = static_cast<float>(mm(34)), kPSlotThickness = static_cast<float>(mm(1.5)),
            kPConnWidth = static_cast<float>(mm(20)), kPConnThickness = static_cast<float>(mm(10)),
            kPCylRadius = static_cast<float>(mm(5)), kPFixedBarLength = static_cast<float>(mm(6));
// LightSensorModel, IrSensorModel
const float kLMass = static_cast<float>(mm(2)), kLBaseWidth = static_cast<float>(mm(34)),
            kLBaseThickness = static_cast<float>(mm(1.5)), kLPlatThickness = static_cast<float>(mm(2)),
            kLPlatWidth = static_cast<float>(mm(16)), kLCylHeight = static_cast<float>(mm(6)),
            kLCylRadius = static_cast<float>(mm(4));
const float kIMass = static_cast<float>(mm(2)), kIBaseWidth = static_cast<float>(mm(34)),
            kIBaseThickness = static_cast<float>(mm(1.5)), kIPlatWidth = static_cast<float>(mm(23.3)),
            kIPlatHeight = static_cast<float>(mm(23)), kIPlatThickness = static_cast<float>(mm(5.5));

enum class Kind { CoreComponent, Hinge, Param, Sensor };

struct Part {
  std::string id;
  Kind kind = Kind::CoreComponent;
  bool isCore = false;     // CoreComponentModel::isCore (root types)
  std::vector<int> nodes;  // simple nodes by RoboGen body id
  int root = 0, tail = 0;  // slot A / slot B simple nodes
  float slotHalf = 0;      // half slot thickness of slot-plate parts
  int otps = 0, otr = 0;   // orientationToParentSlot_, orientationToRoot_
};

int modulo(int x, int y) {
  while (x < 0) x += y;
  return x % y;
}

class Builder {
 public:
  std::vector<OdeBody> bodies;
  std::vector<OdeGeom> geoms;
  std::vector<Node> nodes;
  std::vector<Hinge> hinges;
  std::vector<Part> parts;

  // -- ODE --
  void bodySetQuaternion(int b, const Quat& q) {  // dBodySetQuaternion (dNormalize4, dQtoR)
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
  D3 geomPos(int g) const {
    const OdeGeom& G = geoms[g];
    const OdeBody& B = bodies[G.body];
    if (!G.offset) return B.p;
    D3 p = mul0(B.R, G.offP);
    for (int i = 0; i < 3; ++i) p[i] += B.p[i];
    return p;
  }
  Mat geomR(int g) const {
    const OdeGeom& G = geoms[g];
    const OdeBody& B = bodies[G.body];
    return G.offset ? mul333(B.R, G.offR) : B.R;
  }

  // -- SimpleBody / CompositeBody / AbstractBody --
  V3f position(int n) const {
    const D3 p = nodes[n].composite ? bodies[nodes[n].body].p : geomPos(nodes[n].geom);
    return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
  }
  Quat attitude(int n) const {
    if (nodes[n].composite) {
      const double* q = bodies[nodes[n].body].q;
      return {q[1], q[2], q[3], q[0]};
    }
    return qFromR(geomR(nodes[n].geom));
  }
  void setPosition(int n, V3f p) {
    bodies[nodes[n].body].p = {p.x, p.y, p.z};
    if (!nodes[n].composite) nodes[n].spec = p;
  }
  void setAttitude(int n, const Quat& q) { bodySetQuaternion(nodes[n].body, q); }
  int rootOf(int n) const {
    while (nodes[n].parent >= 0) n = nodes[n].parent;
    return n;
  }

  // Model::addBox / addCylinder: a SimpleBody on a new ODE body.
  int addGeom(float mass, V3f pos, bool box, D3 size, const Quat& att = {}) {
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
  int addBox(float mass, V3f pos, float lx, float ly, float lz) {
    return addGeom(mass, pos, true, {lx, ly, lz});
  }
  int addCylinder(float mass, V3f pos, int direction, float radius, float height) {
    Quat rot;
    if (direction == 1)
      rot = makeRotate(kPi * 90.0 / 180.0, 0, 1, 0);  // osg::inDegrees(90.0) (double)
    else if (direction == 2)
      rot = makeRotate(kPi * 90.0 / 180.0, 1, 0, 0);
    return addGeom(mass, pos, false, {radius, height, 0}, rot);
  }

  // -- Joint (hinge) --
  D3 worldAnchor(const Hinge& h) const {  // dJointGetHingeAnchor
    D3 a = mul0(bodies[h.b1].R, h.anchor1);
    for (int i = 0; i < 3; ++i) a[i] += bodies[h.b1].p[i];
    return a;
  }
  void reconnect(Hinge& h) {  // Joint::reconnect: dJointSetHingeAxis, dJointSetHingeAnchor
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
  void updateAxisAndAngle(Hinge& h) {
    const D3 an = worldAnchor(h);
    const D3 ax = mul0(bodies[h.b1].R, h.axis1);
    h.anchor = {static_cast<float>(an[0]), static_cast<float>(an[1]), static_cast<float>(an[2])};
    h.axis = {static_cast<float>(ax[0]), static_cast<float>(ax[1]), static_cast<float>(ax[2])};
  }
  int attachWithHinge(const std::string& part, int a, int b, V3f axis, V3f anchor) {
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
  struct MassAcc {
    double mass = 0;
    D3 c{};
  };
  void addSubBody(int composite, int n, bool direct, MassAcc& m, std::map<int, Quat>& rotations,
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
  void flatten(int n, std::vector<int>& out) const {
    for (int s : nodes[n].sub) {
      if (nodes[s].composite)
        flatten(s, out);
      else
        out.push_back(s);
    }
  }
  void setBodyDeep(int n, int body) {
    for (int s : nodes[n].sub) {
      nodes[s].body = body;
      if (nodes[s].composite) setBodyDeep(s, body);
    }
  }
  void fixBodies(const std::vector<int>& subBodies, bool multiModel) {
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
  V3f rootPosition(const Part& p) const { return position(p.root); }
  std::vector<int> bodiesToMove(const Part& p) const {
    std::vector<int> out;
    for (int n : p.nodes) {
      const int r = rootOf(n);
      if (nodes[r].composite && nodes[r].multiModel) continue;
      if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
    }
    return out;
  }
  void setRootPosition(const Part& p, V3f pos) {
    const V3f translation = pos - rootPosition(p);
    for (int n : bodiesToMove(p)) setPosition(n, position(n) + translation);
  }
  void setRootAttitude(const Part& p, const Quat& q) {
    const V3f rootPos = rootPosition(p);
    for (int n : bodiesToMove(p)) {
      const V3f rel = position(n) - rootPos;
      setPosition(n, q * rel);
      setAttitude(n, attitude(n) * q);
    }
    setRootPosition(p, rootPos);
  }
  void setOrientationToParentSlot(Part& p, int o) {
    const int delta = o - p.otps;
    p.otps = o;
    p.otr = modulo(p.otr + delta, 4);
  }
  void setParentOrientation(Part& p, int o) { p.otr = modulo(p.otps + o, 4); }

  // slots (getSlot, getSlotAxis, getSlotPosition, getSlotOrientation of each part model)
  int slotNode(const Part& p, int slot) const {
    return p.kind == Kind::CoreComponent || slot == 0 ? p.root : p.tail;
  }
  V3f slotAxis(const Part& p, int slot) const {
    if (p.kind == Kind::CoreComponent) {
      static const V3f axes[4] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
      return attitude(p.root) * axes[slot];
    }
    return attitude(slotNode(p, slot)) * (slot == 0 ? V3f{-1, 0, 0} : V3f{1, 0, 0});
  }
  V3f slotOrientation(const Part& p, int slot) const {
    if (p.kind == Kind::CoreComponent) {
      static const V3f tangents[4] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
      return attitude(p.root) * tangents[slot];
    }
    return attitude(slotNode(p, slot)) * V3f{0, 1, 0};
  }
  V3f slotPosition(const Part& p, int slot) const {
    if (p.kind == Kind::CoreComponent)
      return rootPosition(p) + slotAxis(p, slot) * (kCoreWidth / 2 - kCoreSlotThickness);
    return position(slotNode(p, slot)) + slotAxis(p, slot) * p.slotHalf;
  }
  static bool areAxisParallel(V3f a, V3f b) {
    return std::fabs(dot(a, b) - length(a) * length(b)) < 1e-5;  // RobogenUtils::EPSILON_2
  }

  // RobogenUtils::connect(a, slotA, b, slotB), ENFORCE_PLANAR
  void connect(Part& a, int slotA, Part& b, int slotB) {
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

  // createModel + initModel
  Part makePart(const BodyNode& n) {
    Part p;
    p.id = n.id;
    auto box = [&](float mass, V3f pos, float lx, float ly, float lz) {
      const int id = addBox(mass, pos, lx, ly, lz);
      return id;
    };
    switch (n.type) {
      case PartType::Core:
      case PartType::CoreNoImu:
      case PartType::FixedBrick: {
        p.kind = Kind::CoreComponent;
        p.isCore = n.type != PartType::FixedBrick;
        const int b = box(p.isCore ? kCoreMass : kBrickMass, {0, 0, 0}, kCoreWidth, kCoreWidth, kCoreHeight);
        p.nodes = {b};
        p.root = p.tail = b;
        break;
      }
      case PartType::ActiveHinge: {
        p.kind = Kind::Hinge;
        p.slotHalf = kAhSlotThickness / 2;
        const int root = box(kAhMassSlot, {0, 0, 0}, kAhSlotThickness, kAhSlotWidth, kAhSlotWidth);
        const double xFrame = kAhFrameLength / 2 + kAhSlotThickness / 2;
        const int frame = box(kAhMassFrame, {static_cast<float>(xFrame), kAhServoPosOffset, 0},
                              kAhFrameLength, kAhFrameWidth, kAhFrameHeight);
        const double xServo =
            xFrame + (kAhFrameRotOffset - (kAhFrameLength / 2)) + kAhServoRotOffset - kAhServoLength / 2;
        const int servo = box(kAhMassServo, {static_cast<float>(xServo), kAhServoPosOffset, 0},
                              kAhServoLength, kAhServoWidth, kAhServoHeight);
        const double xTail = xServo + kAhServoLength / 2 + kAhSlotThickness / 2;
        const int tail =
            box(kAhMassSlot, {static_cast<float>(xTail), 0, 0}, kAhSlotThickness, kAhSlotWidth, kAhSlotWidth);
        fixBodies({root, frame}, false);
        attachWithHinge(n.id, frame, servo, {0, 1, 0}, {kAhSlotThickness / 2 + kAhFrameRotOffset, 0, 0});
        fixBodies({servo, tail}, false);
        p.nodes = {root, tail, frame, servo};
        p.root = root;
        p.tail = tail;
        break;
      }
      case PartType::PassiveHinge: {
        p.kind = Kind::Hinge;
        p.slotHalf = kHSlotThickness / 2;
        const float separation = 0;
        const int root = box(kHMassSlot, {0, 0, 0}, kHSlotThickness, kHSlotWidth, kHSlotWidth);
        const double xPartA = kHSlotThickness / 2 + separation + kHConnLength / 2;
        const int partA =
            box(kHMassFrame, {static_cast<float>(xPartA), 0, 0}, kHConnLength, kHConnThickness, kHConnHeight);
        const double xPartB = xPartA + (kHConnLength / 2 - (kHConnLength - kHConnRotOffset)) * 2;
        const int partB =
            box(kHMassFrame, {static_cast<float>(xPartB), 0, 0}, kHConnLength, kHConnThickness, kHConnHeight);
        const double xTail = xPartB + kHConnLength / 2 + separation + kHSlotThickness / 2;
        const int tail =
            box(kHMassSlot, {static_cast<float>(xTail), 0, 0}, kHSlotThickness, kHSlotWidth, kHSlotWidth);
        fixBodies({root, partA}, false);
        attachWithHinge(
            n.id, partA, partB, {0, 0, 1},
            {static_cast<float>(xPartA + (kHConnLength / 2 - (kHConnLength - kHConnRotOffset))), 0, 0});
        fixBodies({partB, tail}, false);
        p.nodes = {root, tail, partA, partB};
        p.root = root;
        p.tail = tail;
        break;
      }
      case PartType::ParametricJoint: {
        p.kind = Kind::Param;
        p.slotHalf = kPSlotThickness / 2;
        const BarParams bar = barParams(n.params);
        // RoboGen's evolvable parameters are floats (robogen.proto); the tilt in degrees, rotation 0
        const float lengthParam = static_cast<float>(bar.length);
        const float angleA = static_cast<float>(bar.tiltRad * 180.0 / kPi), angleB = 0.0f;
        const float connLength = lengthParam + kPCylRadius;
        const int root = box(kPMassSlot, {0, 0, 0}, kPSlotThickness, kPSlotWidth, kPSlotWidth);
        const V3f fixedBarPos{static_cast<float>(kPSlotThickness / 2. + kPFixedBarLength / 2.), 0, 0};
        const int fixedBar =
            box(kPMassPerM * kPFixedBarLength, fixedBarPos, kPFixedBarLength, kPConnWidth, kPConnThickness);
        fixBodies({root, fixedBar}, false);
        const V3f cylPos{static_cast<float>(fixedBarPos.x + kPFixedBarLength / 2.), 0, 0};
        const int cyl = addCylinder(kPMassPerM * kPCylRadius, cylPos, 2, kPCylRadius, kPConnWidth);
        fixBodies({fixedBar, cyl}, false);
        const int conn = box(kPMassPerM * connLength, {0, 0, 0}, connLength, kPConnWidth, kPConnThickness);
        const Quat rotA = makeRotate(static_cast<double>(inDegreesF(angleA)), 0, 1, 0);
        const V3f connPos = cylPos + rotA * V3f{static_cast<float>(connLength / 2.), 0, 0};
        setAttitude(conn, rotA);
        setPosition(conn, connPos);
        fixBodies({cyl, conn}, false);
        const int tail = box(kPMassSlot, {0, 0, 0}, kPSlotThickness, kPSlotWidth, kPSlotWidth);
        const Quat rotB = makeRotate(static_cast<double>(inDegreesF(angleB)), 1, 0, 0) * rotA;
        const V3f tailPos = connPos + rotB * V3f{connLength / 2 + kPSlotThickness / 2, 0, 0};
        setAttitude(tail, rotB);
        setPosition(tail, tailPos);
        fixBodies({conn, tail}, false);
        p.nodes = {root, tail, conn, fixedBar, cyl};
        p.root = root;
        p.tail = tail;
        break;
      }
      case PartType::LightSensor: {
        p.kind = Kind::Sensor;
        p.slotHalf = kLBaseThickness / 2;
        const int root =
            box(static_cast<float>(kLMass / 3.0), {0, 0, 0}, kLBaseThickness, kLBaseWidth, kLBaseWidth);
        const int plat = box(static_cast<float>(kLMass / 3.0),
                             {static_cast<float>(kLBaseThickness / 2.0 + kLPlatThickness / 2.0), 0, 0},
                             kLPlatThickness, kLPlatWidth, kLPlatWidth);
        fixBodies({root, plat}, false);
        const int cyl = addCylinder(
            static_cast<float>(kLMass / 3.0),
            {static_cast<float>(kLBaseThickness / 2.0 + kLPlatThickness + kLCylHeight / 2.0), 0, 0}, 1,
            kLCylRadius, kLCylHeight);
        fixBodies({plat, cyl}, false);
        p.nodes = {root, plat, cyl};
        p.root = p.tail = root;
        break;
      }
      case PartType::IrSensor: {
        p.kind = Kind::Sensor;
        p.slotHalf = kIBaseThickness / 2;
        const int root =
            box(static_cast<float>(kIMass / 2.0), {0, 0, 0}, kIBaseThickness, kIBaseWidth, kIBaseWidth);
        const int plat = box(static_cast<float>(kIMass / 2.0),
                             {static_cast<float>(kIBaseThickness / 2.0 + kIPlatThickness / 2.0), 0, 0},
                             kIPlatThickness, kIPlatWidth, kIPlatHeight);
        fixBodies({root, plat}, false);
        p.nodes = {root, plat};
        p.root = p.tail = root;
        break;
      }
      default:
        throw Error("robogenBuildPoses: part '" + n.id + "' (" + std::string(partSpec(n.type).robogenType) +
                    ") is not emulated (only RoboGen's planar non-rotational parts are)");
    }
    setOrientationToParentSlot(p, n.orientation);
    return p;
  }

  // dGeomGetAABB's lower z (dxBox / dxCylinder::computeAABB)
  double minZ(int g) const {
    const Mat R = geomR(g);
    const D3 pos = geomPos(g);
    const OdeGeom& G = geoms[g];
    double zrange;
    if (G.box)
      zrange =
          0.5 * (std::fabs(R[8] * G.size[0]) + std::fabs(R[9] * G.size[1]) + std::fabs(R[10] * G.size[2]));
    else
      zrange = std::fabs(R[8] * G.size[0]) + std::fabs(R[9] * G.size[0]) + 0.5 * std::fabs(R[10] * G.size[1]);
    return pos[2] - zrange;
  }
};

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
