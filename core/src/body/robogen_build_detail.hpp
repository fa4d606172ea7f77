// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the body library: the pieces of RoboGen's float build emulation (robogen_build.hpp) that its
// files share: the arithmetic of the libraries RoboGen calls (OpenSceneGraph 3.6's osg::Vec3f and osg::Quat,
// ODE 0.16's double-precision rotations), the ODE bodies and geoms, RoboGen's SimpleBody / CompositeBody
// tree and hinges, its parts, and the Builder that holds them all. The Builder's operations are in
// robogen_build_model.cpp (ODE, the bodies, the Model's placement and RobogenUtils::connect), its part models
// in robogen_build_parts.cpp, the build sequence in robogen_build.cpp.
//
// Every file that includes this one starts with robogen_build.cpp's pragma (GCC's SLP vectorizer off), which
// the inline functions here need as much as the files' own: the build is float-exact only without it.

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"

namespace recolab::body::detail {

// ---- osg::Vec3f, osg::Vec3d, osg::Quat (OpenSceneGraph 3.6 headers and src/osg/Quat.cpp) ----
struct V3f {
  float x = 0, y = 0, z = 0;
};
inline V3f operator+(V3f a, V3f b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3f operator-(V3f a, V3f b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3f operator-(V3f a) {
  return {-a.x, -a.y, -a.z};
}
inline V3f operator*(V3f a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline float dot(V3f a, V3f b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3f cross(V3f a, V3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(V3f a) {
  return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
}

struct V3d {
  double x = 0, y = 0, z = 0;
};
inline V3d cross(V3d a, V3d b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct Quat {
  double x = 0, y = 0, z = 0, w = 1;
};
// osg::Quat::operator*: rotation by a, then by b.
inline Quat operator*(const Quat& a, const Quat& b) {
  return {b.w * a.x + b.x * a.w + b.y * a.z - b.z * a.y, b.w * a.y - b.x * a.z + b.y * a.w + b.z * a.x,
          b.w * a.z + b.x * a.y - b.y * a.x + b.z * a.w, b.w * a.w - b.x * a.x - b.y * a.y - b.z * a.z};
}
// osg::Quat::operator*(const Vec3f&): the nVidia SDK form, in float.
inline V3f operator*(const Quat& q, V3f v) {
  const V3f qv{static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z)};
  V3f uv = cross(qv, v);
  V3f uuv = cross(qv, uv);
  uv = uv * static_cast<float>(2.0f * q.w);
  uuv = uuv * 2.0f;
  return (v + uv) + uuv;
}
inline Quat makeRotate(double angle, double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  if (len < 0.0000001) return {};
  const double inv = 1.0 / len, c = std::cos(0.5 * angle), s = std::sin(0.5 * angle);
  return {x * s * inv, y * s * inv, z * s * inv, c};
}
inline Quat makeRotate(double angle, V3f a) {
  return makeRotate(angle, a.x, a.y, a.z);
}
// osg::Quat::makeRotate(const Vec3f& from, const Vec3f& to), via Vec3d.
inline Quat makeRotate(V3f fromF, V3f toF) {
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
inline void getRotate(const Quat& q, double& angle, V3f& axis) {
  const double sinhalf = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  angle = 2.0 * std::atan2(sinhalf, q.w);
  if (sinhalf != 0.0)
    axis = {static_cast<float>(q.x / sinhalf), static_cast<float>(q.y / sinhalf),
            static_cast<float>(q.z / sinhalf)};
  else
    axis = {0.0f, 0.0f, 1.0f};
}
constexpr double kPi = 3.14159265358979323846;
inline float inDegreesF(float a) {
  return a * static_cast<float>(kPi) / 180.0f;
}  // osg::inDegrees(float)

// ---- ODE 0.16, double precision (rotation.cpp, odemath.cpp, ode.cpp, collision_kernel.cpp, joints) ----
using Mat = std::array<double, 12>;     // dMatrix3, row-major with stride 4
inline Mat rFromQ(const double q[4]) {  // dRfromQ, q = (w, x, y, z)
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
inline Quat qFromR(const Mat& R) {  // dQfromR, returned in osg order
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
inline D3 mul0(const Mat& R, const D3& v) {  // dMultiply0_331: R v
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[4] * v[0] + R[5] * v[1] + R[6] * v[2],
          R[8] * v[0] + R[9] * v[1] + R[10] * v[2]};
}
inline D3 mul1(const Mat& R, const D3& v) {  // dMultiply1_331: R^T v
  return {R[0] * v[0] + R[4] * v[1] + R[8] * v[2], R[1] * v[0] + R[5] * v[1] + R[9] * v[2],
          R[2] * v[0] + R[6] * v[1] + R[10] * v[2]};
}
inline Mat mul333(const Mat& A, const Mat& B) {  // dMultiply0_333
  Mat C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      C[i * 4 + j] = A[i * 4] * B[j] + A[i * 4 + 1] * B[4 + j] + A[i * 4 + 2] * B[8 + j];
  return C;
}
inline D3 normalize3(D3 a) {  // dxSafeNormalize3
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

// RoboGen's constants are floats, as declared in its part models (robogen_build_parts.cpp holds them); these
// are CoreComponentModel's, which its slots need too.
constexpr double mm(double x) {
  return x / 1000.0;
}  // inMm / inGrams
const float kCoreWidth = static_cast<float>(mm(41));
const float kCoreSlotThickness = static_cast<float>(mm(1.5));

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

// The build's state: ODE's bodies and geoms, RoboGen's bodies, hinges and parts.
class Builder {
 public:
  std::vector<OdeBody> bodies;
  std::vector<OdeGeom> geoms;
  std::vector<Node> nodes;
  std::vector<Hinge> hinges;
  std::vector<Part> parts;

  // ---- robogen_build_model.cpp ----
  // -- ODE --
  void bodySetQuaternion(int b, const Quat& q);
  D3 geomPos(int g) const;
  Mat geomR(int g) const;
  double minZ(int g) const;

  // -- SimpleBody / CompositeBody / AbstractBody --
  V3f position(int n) const;
  Quat attitude(int n) const;
  void setPosition(int n, V3f p);
  void setAttitude(int n, const Quat& q);
  int rootOf(int n) const;
  int addGeom(float mass, V3f pos, bool box, D3 size, const Quat& att = {});
  int addBox(float mass, V3f pos, float lx, float ly, float lz);
  int addCylinder(float mass, V3f pos, int direction, float radius, float height);

  // -- Joint (hinge) --
  D3 worldAnchor(const Hinge& h) const;
  void reconnect(Hinge& h);
  void updateAxisAndAngle(Hinge& h);
  int attachWithHinge(const std::string& part, int a, int b, V3f axis, V3f anchor);

  // -- CompositeBody::init --
  struct MassAcc {
    double mass = 0;
    D3 c{};
  };
  void addSubBody(int composite, int n, bool direct, MassAcc& m, std::map<int, Quat>& rotations,
                  std::set<int>& destroy);
  void flatten(int n, std::vector<int>& out) const;
  void setBodyDeep(int n, int body);
  void fixBodies(const std::vector<int>& subBodies, bool multiModel);

  // -- Model --
  V3f rootPosition(const Part& p) const;
  std::vector<int> bodiesToMove(const Part& p) const;
  void setRootPosition(const Part& p, V3f pos);
  void setRootAttitude(const Part& p, const Quat& q);
  void setOrientationToParentSlot(Part& p, int o);
  void setParentOrientation(Part& p, int o);
  int slotNode(const Part& p, int slot) const;
  V3f slotAxis(const Part& p, int slot) const;
  V3f slotOrientation(const Part& p, int slot) const;
  V3f slotPosition(const Part& p, int slot) const;
  static bool areAxisParallel(V3f a, V3f b);
  void connect(Part& a, int slotA, Part& b, int slotB);

  // ---- robogen_build_parts.cpp ----
  Part makePart(const BodyNode& n);
};

}  // namespace recolab::body::detail
