// SPDX-License-Identifier: GPL-3.0-or-later
// Geometry of parts and assembled bodies. Bodies of the Robogen model (the default) are built as RoboGen
// builds them (lis-epfl/robogen 8b710b9: src/model/components/*Model.cpp for the parts,
// src/utils/RobogenUtils.cpp `connect` and src/PartList.h ENFORCE_PLANAR for the assembly); bodies of the
// Recolab3 model keep the build of physics revisions 1-3 (geometry_recolab3.cpp).
//
// Part frame (every part but the root core): origin at the point where the part touches its parent (its
// slot-0 point), +x pointing away from the parent, +y along the slot's reference direction (RoboGen's
// "slot orientation" vector). The core's frame is at its centre, +z up. Dimensions (mm; t = 1.5 slot
// plate, see parts.hpp dims):
// - Core / fixed brick: 41 x 41 x 35.5 box. Slot points 19 mm from the centre along each face normal.
//   Reference direction +y on the +-x faces, +z on the +-y faces. A brick's centre is at x = 19 (plus a
//   3 mm gap when its parent is the core or a brick).
// - Active hinge: slot plate at x = 0.75, frame 20.5 x 36 x 13 at x = 11.75 (y = 0.5), servo
//   27.5 x 36.5 x 16.25 at x = 23.25 (y = 0.5), slot plate at x = 37.75; hinge at x = 15.5 about +y;
//   child slot at x = 38.5. Link 0 = plate + frame, link 1 = servo + plate.
// - Passive hinge: plate at 0.75, leaves 20.5 x 2 x 20 at 11.75 and 28.25, plate at 39.25; hinge at
//   x = 20 about +z; child slot at 40.
// - Parametric joint (length L, tilt a): plate at 0.75, fixed bar 6 x 20 x 10 at 4.5, cylinder r 5 x 20
//   (boxed 10 x 20 x 10) at 7.5, bar (L + 5) x 20 x 10 turned by a about +y from the cylinder centre,
//   then a plate; positive tilt points the bar down. One link.
// - Light sensor: plate, platform 2 x 16 x 16 at 2.5, cylinder r 4 x 6 along x (boxed) at 6.5;
//   IR sensor: plate, platform 5.5 x 23.3 x 23 at 4.25. Both read at x = 6.75, looking along +x.
// - Rotator: plate at 0.75, servo 36.8 x 14 x 14 at 19.9, turning plate 9 x 34 x 34 at 33.8 (link 1); axis
//   +x through the turning plate's centre; child slot at 38.3.
// - Passive wheel (radius r): plate at 0.75, axle r 5 x 9.25 at 6.125, wheel r x 3 at 6.125 (link 1, turning
//   about +x through its centre). No child slot (RoboGen's reader would put a child on the parent-side
//   plate).
// - Active wheel (radius r): plate, servo as the rotator's, wheel r x 3 at 30.8 (link 1, axis +x).
// - Active wheg (radius r): plate, servo, a hub of radius 9 r / 30 mm x 4 at 30.3 and three 4 x 4 x r spokes
//   at 60, 180 and 300 degrees about +x, centred (9 r / 30 + r / 2) from the axis (link 1, axis +x).
// The bar's and the light sensor's small cylinders are boxes of the same extent and mass; the wheels, the
// axle and the wheg's hub are true cylinders (Box::cylinder).
//
// Assembly (RoboGen's connect): a child's frame is its parent's slot frame (x = outward face normal,
// y = reference direction) turned by -k quarter turns about x, i.e. k quarter turns about the axis
// pointing into the parent, where k is the child's orientation after RoboGen's planar rule: a fixed
// brick always takes the turn that keeps it level with the core (its own orientation is ignored), a
// parametric joint the turn that keeps its bar bending in the plane, other parts their own orientation.
// The rule needs each part's orientation relative to the core (RoboGen's orientationToRoot), tracked
// down the tree.

#include "recolab/body/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "geometry_detail.hpp"

namespace recolab::body {

namespace {

using namespace dims;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kQuarterTurn = std::numbers::pi / 2.0;
constexpr double kDegToRad = std::numbers::pi / 180.0;
// Cross-product axes shorter than this come from (nearly) parallel edges and carry no information.
constexpr double kParallelEps = 1e-9;

// RoboGen's faces of a core or brick (CoreComponentModel's slot enum under ENFORCE_PLANAR).
enum class Face { Left = 0, Right = 1, Front = 2, Back = 3 };
// ReCoLab's child slots in RoboGen faces. Core slots 0..3 point +x, +y, -x, -y; brick slots 0..2 point
// away from the parent (+x), +y and -y of the brick.
constexpr std::array<Face, 4> kCoreSlotFaces{Face::Right, Face::Back, Face::Left, Face::Front};
constexpr std::array<Face, 3> kBrickSlotFaces{Face::Right, Face::Back, Face::Front};

Box box(const Vector3d& center, const Vector3d& size, double mass,
        const Matrix3d& axes = Matrix3d::Identity()) {
  return detail::makeBox(center, size, mass, axes);
}

Vector3d slotPlateSize() {
  return {kSlotThickness, kSlotWidth, kSlotWidth};
}

// A slot frame at `origin` with +x along the outward normal `n` and +y along the reference direction `ref`.
Isometry3d slotFrame(const Vector3d& origin, const Vector3d& n, const Vector3d& ref) {
  Isometry3d f = Isometry3d::Identity();
  f.linear().col(0) = n;
  f.linear().col(1) = ref;
  f.linear().col(2) = n.cross(ref);
  f.translation() = origin;
  return f;
}

// Outward normal and reference direction of a RoboGen brick face, in the brick's centre frame.
std::pair<Vector3d, Vector3d> faceAxes(Face f) {
  switch (f) {
    case Face::Left:
      return {-Vector3d::UnitX(), Vector3d::UnitY()};
    case Face::Right:
      return {Vector3d::UnitX(), Vector3d::UnitY()};
    case Face::Front:
      return {-Vector3d::UnitY(), Vector3d::UnitZ()};
    case Face::Back:
      return {Vector3d::UnitY(), Vector3d::UnitZ()};
  }
  return {Vector3d::UnitX(), Vector3d::UnitY()};
}

// A core or brick whose centre is at `centre` of the part frame, with child slots on `faces`.
template <std::size_t N>
PartGeometry brickLike(const Vector3d& centre, double mass, const std::array<Face, N>& faces) {
  PartGeometry g;
  g.links.push_back({{box(centre, {kBrickSize, kBrickSize, kBrickHeight}, mass)}});
  for (Face f : faces) {
    const auto [n, ref] = faceAxes(f);
    g.childSlots.push_back(slotFrame(centre + kBrickSlotDepth * n, n, ref));
    g.childSlotLink.push_back(0);
  }
  return g;
}

PartGeometry activeHingeGeometry() {
  const double t = kSlotThickness;
  const double root = t / 2;  // the parent-side plate's centre
  const double frame = root + t / 2 + kFrameLength / 2;
  const double servo =
      frame + (kFrameRotationOffset - kFrameLength / 2) + kServoRotationOffset - kServoLength / 2;
  const double tail = servo + kServoLength / 2 + t / 2;
  PartGeometry g;
  g.links.push_back(
      {{box({root, 0, 0}, slotPlateSize(), kHingeSlotMass),
        box({frame, kServoPositionOffset, 0}, {kFrameLength, kFrameWidth, kFrameHeight}, kFrameMass)}});
  g.links.push_back(
      {{box({servo, kServoPositionOffset, 0}, {kServoLength, kServoWidth, kServoHeight}, kServoMass),
        box({tail, 0, 0}, slotPlateSize(), kHingeSlotMass)}});
  g.hasJoint = true;
  g.jointPivot = {root + t / 2 + kFrameRotationOffset, 0, 0};
  g.jointAxis = Vector3d::UnitY();
  g.childSlots = {slotFrame({tail + t / 2, 0, 0}, Vector3d::UnitX(), Vector3d::UnitY())};
  g.childSlotLink = {1};
  return g;
}

PartGeometry passiveHingeGeometry() {
  const double t = kSlotThickness;
  const double l = kPassiveLeafLength;
  const Vector3d leaf{l, kPassiveLeafThickness, kPassiveLeafHeight};
  const double root = t / 2;
  const double leafA = root + t / 2 + l / 2;
  const double toAxis = l / 2 - (l - kPassiveRotationOffset);  // leaf centre to hinge axis
  const double leafB = leafA + 2 * toAxis;
  const double tail = leafB + l / 2 + t / 2;
  PartGeometry g;
  g.links.push_back(
      {{box({root, 0, 0}, slotPlateSize(), kHingeSlotMass), box({leafA, 0, 0}, leaf, kPassiveLeafMass)}});
  g.links.push_back(
      {{box({leafB, 0, 0}, leaf, kPassiveLeafMass), box({tail, 0, 0}, slotPlateSize(), kHingeSlotMass)}});
  g.hasJoint = true;
  g.jointPivot = {leafA + toAxis, 0, 0};
  g.jointAxis = Vector3d::UnitZ();
  g.childSlots = {slotFrame({tail + t / 2, 0, 0}, Vector3d::UnitX(), Vector3d::UnitY())};
  g.childSlotLink = {1};
  return g;
}

PartGeometry parametricGeometry(std::span<const double> params) {
  const BarParams bp = barParams(params);
  const double t = kSlotThickness;
  const double root = t / 2;
  const Vector3d fixedBar{root + t / 2 + kBarFixedLength / 2, 0, 0};
  const Vector3d cylinder = fixedBar + Vector3d(kBarFixedLength / 2, 0, 0);
  const double barLength = bp.length + kBarRadius;  // RoboGen lengthens the bar by the cylinder radius
  const Matrix3d rot = Eigen::AngleAxisd(bp.tiltRad, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d bar = cylinder + rot * Vector3d(barLength / 2, 0, 0);
  const Vector3d tail = bar + rot * Vector3d(barLength / 2 + t / 2, 0, 0);
  PartGeometry g;
  Link link;
  link.boxes.push_back(box({root, 0, 0}, slotPlateSize(), kBarSlotMass));
  link.boxes.push_back(
      box(fixedBar, {kBarFixedLength, kBarWidth, kBarThickness}, kBarMassPerMetre * kBarFixedLength));
  // Only half of the cylinder stands out of the bars, so RoboGen weighs it as one radius of bar.
  link.boxes.push_back(
      box(cylinder, {2 * kBarRadius, kBarWidth, 2 * kBarRadius}, kBarMassPerMetre * kBarRadius));
  link.boxes.push_back(box(bar, {barLength, kBarWidth, kBarThickness}, kBarMassPerMetre * barLength, rot));
  link.boxes.push_back(box(tail, slotPlateSize(), kBarSlotMass, rot));
  g.links.push_back(std::move(link));
  Isometry3d slot = Isometry3d::Identity();
  slot.linear() = rot;
  slot.translation() = tail + rot * Vector3d(t / 2, 0, 0);
  g.childSlots = {slot};
  g.childSlotLink = {0};
  return g;
}

PartGeometry lightSensorGeometry() {
  const double t = kSlotThickness;
  const double m = kLightSensorMass / 3;
  PartGeometry g;
  g.links.push_back({{box({t / 2, 0, 0}, slotPlateSize(), m),
                      box({t + kLightPlatformThickness / 2, 0, 0},
                          {kLightPlatformThickness, kLightPlatformWidth, kLightPlatformWidth}, m),
                      box({t + kLightPlatformThickness + kLightSensorHeight / 2, 0, 0},
                          {kLightSensorHeight, 2 * kLightSensorRadius, 2 * kLightSensorRadius}, m)}});
  g.sensorFrame = Isometry3d::Identity();
  g.sensorFrame.translate(Vector3d(t / 2 + kSensorDisplacement, 0, 0));
  return g;
}

PartGeometry irSensorGeometry() {
  const double t = kSlotThickness;
  const double m = kIrSensorMass / 2;
  PartGeometry g;
  g.links.push_back({{box({t / 2, 0, 0}, slotPlateSize(), m),
                      box({t + kIrSensorX / 2, 0, 0}, {kIrSensorX, kIrSensorY, kIrSensorZ}, m)}});
  g.sensorFrame = Isometry3d::Identity();
  g.sensorFrame.translate(Vector3d(t / 2 + kSensorDisplacement, 0, 0));
  return g;
}

// The slot plate and (active parts) the servo of a rotational component, as link 0; returns the servo's
// far end (x) for the active ones, the plate's face otherwise.
double rotationalBase(Link& link, bool servo) {
  const double t = kSlotThickness;
  link.boxes.push_back(box({t / 2, 0, 0}, slotPlateSize(), kRotationalSlotMass));
  if (!servo) return t;
  const double x = t + kRotServoLength / 2;
  link.boxes.push_back(box({x, 0, 0}, {kRotServoLength, kRotServoWidth, kRotServoHeight}, kRotServoMass));
  return x + kRotServoLength / 2;
}

PartGeometry rotatorGeometry() {
  PartGeometry g;
  Link base;
  const double end = rotationalBase(base, true);
  const double plate = end - kRotatorConnectionThickness / 2;
  g.links.push_back(std::move(base));
  g.links.push_back(
      {{box({plate, 0, 0}, {kRotatorConnectionThickness, kRotatorConnectionWidth, kRotatorConnectionWidth},
            kRotatorConnectionMass)}});
  g.hasJoint = true;
  g.jointPivot = {plate, 0, 0};
  g.jointAxis = Vector3d::UnitX();
  g.childSlots = {slotFrame({end, 0, 0}, Vector3d::UnitX(), Vector3d::UnitY())};
  g.childSlotLink = {1};
  return g;
}

PartGeometry passiveWheelGeometry(std::span<const double> params) {
  PartGeometry g;
  Link base;
  const double face = rotationalBase(base, false);
  base.boxes.push_back(
      detail::makeCylinder({face + kAxleLength / 2, 0, 0}, kAxleRadius, kAxleLength, kAxleMass));
  const double centre = face + kWheelAxleOffset;
  g.links.push_back(std::move(base));
  g.links.push_back(
      {{detail::makeCylinder({centre, 0, 0}, wheelRadius(params), kWheelThickness, kPassiveWheelMass)}});
  g.hasJoint = true;
  g.jointPivot = {centre, 0, 0};
  g.jointAxis = Vector3d::UnitX();
  return g;
}

PartGeometry activeWheelGeometry(std::span<const double> params) {
  PartGeometry g;
  Link base;
  const double end = rotationalBase(base, true);
  const double centre = end - kWheelAttachmentThickness - kWheelThickness / 2;
  g.links.push_back(std::move(base));
  g.links.push_back(
      {{detail::makeCylinder({centre, 0, 0}, wheelRadius(params), kWheelThickness, kActiveWheelMass)}});
  g.hasJoint = true;
  g.jointPivot = {centre, 0, 0};
  g.jointAxis = Vector3d::UnitX();
  return g;
}

PartGeometry activeWhegGeometry(std::span<const double> params) {
  const double r = wheelRadius(params);
  const double hub = kWhegBaseRadius * r / kWheelMinRadius;  // RoboGen scales the hub with the radius
  PartGeometry g;
  Link base;
  const double end = rotationalBase(base, true);
  const double centre = end - kWheelAttachmentThickness - kWhegThickness / 2;
  g.links.push_back(std::move(base));
  Link wheg;
  wheg.boxes.push_back(detail::makeCylinder({centre, 0, 0}, hub, kWhegThickness, kWhegMass / 4));
  for (const double deg : {60.0, 180.0, 300.0}) {
    const double a = deg * kDegToRad;
    const Matrix3d rot = Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix();
    const double d = hub + r / 2;  // spoke centre from the axis, along the spoke (rot * +z)
    wheg.boxes.push_back(
        box(Vector3d(centre, 0, 0) + d * rot.col(2), {kWhegThickness, kWhegWidth, r}, kWhegMass / 4, rot));
  }
  g.links.push_back(std::move(wheg));
  g.hasJoint = true;
  g.jointPivot = {centre, 0, 0};
  g.jointAxis = Vector3d::UnitX();
  return g;
}

PartGeometry robogenPartGeometry(PartType type, std::span<const double> params) {
  switch (type) {
    case PartType::Core:
    case PartType::CoreNoImu:
      return brickLike(Vector3d::Zero(), kCoreMass, kCoreSlotFaces);
    case PartType::Rotator:
      return rotatorGeometry();
    case PartType::PassiveWheel:
      return passiveWheelGeometry(params);
    case PartType::ActiveWheel:
      return activeWheelGeometry(params);
    case PartType::ActiveWheg:
      return activeWhegGeometry(params);
    case PartType::FixedBrick:
      return brickLike(Vector3d(kBrickSlotDepth, 0, 0), kBrickMass, kBrickSlotFaces);
    case PartType::ParametricJoint:
      return parametricGeometry(params);
    case PartType::ActiveHinge:
      return activeHingeGeometry();
    case PartType::PassiveHinge:
      return passiveHingeGeometry();
    case PartType::LightSensor:
      return lightSensorGeometry();
    case PartType::IrSensor:
      return irSensorGeometry();
  }
  return brickLike(Vector3d::Zero(), kCoreMass, kCoreSlotFaces);  // unreachable for valid enum values
}

int mod4(int v) {
  return ((v % 4) + 4) % 4;
}

bool brickLikeType(PartType t) {
  return isCore(t) || t == PartType::FixedBrick;
}

// RoboGen's face for child slot `slot` of a core or brick.
Face robogenFace(PartType type, int slot) {
  return isCore(type) ? kCoreSlotFaces[static_cast<std::size_t>(slot)]
                      : kBrickSlotFaces[static_cast<std::size_t>(slot)];
}

// The planar rule (RoboGen's connect under ENFORCE_PLANAR): the orientation a child is actually turned
// by, and its orientation relative to the core, from its parent's.
struct PlanarTurn {
  int turn = 0;    ///< quarter turns applied at the slot
  int toRoot = 0;  ///< the child's orientation relative to the core
};
PlanarTurn planarTurn(PartType parentType, int parentToRoot, int slot, PartType childType, int orientation) {
  int parent = parentToRoot;
  if (brickLikeType(parentType)) {
    switch (robogenFace(parentType, slot)) {
      case Face::Left:
        parent = mod4(parentToRoot + 2);
        break;
      case Face::Right:
        break;
      case Face::Front:
      case Face::Back:
        parent = mod4(parentToRoot + 3);
        break;
    }
  }
  if (childType == PartType::FixedBrick) return {mod4(-parent), 0};
  if (childType == PartType::ParametricJoint) return {mod4(1 - parent), 1};
  return {orientation, mod4(orientation + parent)};
}

// Bounding sphere of an oriented box.
double boxRadius(const OrientedBox& b) {
  return b.halfExtents.norm();
}

// The 8 corners of a box.
std::array<Vector3d, 8> corners(const OrientedBox& b) {
  std::array<Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Vector3d s{(i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0};
    c[static_cast<std::size_t>(i)] = b.center + b.axes * s.cwiseProduct(b.halfExtents);
  }
  return c;
}

// Frame of `child` in its parent's part frame.
Isometry3d childPose(BodyModel model, const PlacedPart& parent, const BodyNode& child, int turn) {
  const PartGeometry& g = parent.geometry;
  if (model == BodyModel::Recolab3) return detail::recolab3ChildFrame(g, child.parentSlot, child.orientation);
  Isometry3d f = g.childSlots.at(static_cast<std::size_t>(child.parentSlot));
  if (brickLikeType(parent.node->type) && child.type == PartType::FixedBrick)
    f.translate(Vector3d(kBrickBrickGap, 0, 0));
  f.rotate(Eigen::AngleAxisd(-turn * kQuarterTurn, Vector3d::UnitX()));
  return f;
}

void assembleInto(BodyModel model, const BodyNode& node, const Isometry3d& pose, int parentIndex,
                  int parentLink, int toRoot, std::vector<PlacedPart>& out) {
  PlacedPart p;
  p.node = &node;
  p.index = static_cast<int>(out.size());
  p.parentIndex = parentIndex;
  p.parentLink = parentLink;
  p.pose = pose;
  p.geometry = partGeometry(node.type, node.params, model);
  out.push_back(std::move(p));
  const auto self = static_cast<std::size_t>(out.size() - 1);
  std::vector<const BodyNode*> kids;
  for (const auto& c : node.children) kids.push_back(&c);
  std::stable_sort(kids.begin(), kids.end(),
                   [](const BodyNode* a, const BodyNode* b) { return a->parentSlot < b->parentSlot; });
  for (const BodyNode* c : kids) {
    const auto slot = static_cast<std::size_t>(c->parentSlot);
    if (slot >= out[self].geometry.childSlots.size()) continue;  // invalid tree; checkBody reports it
    // Copy what we need: `out` may reallocate while recursing.
    const PlanarTurn turn = planarTurn(node.type, toRoot, c->parentSlot, c->type, c->orientation);
    const Isometry3d childFrame = out[self].pose * childPose(model, out[self], *c, turn.turn);
    const int link = out[self].geometry.childSlotLink[slot];
    assembleInto(model, *c, childFrame, static_cast<int>(self), link, turn.toRoot, out);
  }
}

}  // namespace

double Link::mass() const {
  double m = 0.0;
  for (const auto& b : boxes) m += b.mass;
  return m;
}

BarParams barParams(std::span<const double> params) {
  const double p0 = params.size() > 0 ? std::clamp(params[0], 0.0, 1.0) : 0.5;
  const double p1 = params.size() > 1 ? std::clamp(params[1], 0.0, 1.0) : 0.5;
  return {kBarMinLength + p0 * (kBarMaxLength - kBarMinLength),
          (kBarMinTiltDeg + p1 * (kBarMaxTiltDeg - kBarMinTiltDeg)) * kDegToRad};
}

std::array<double, 2> barNormalised(double lengthMetres, double tiltDegrees) {
  return {(lengthMetres - kBarMinLength) / (kBarMaxLength - kBarMinLength),
          (tiltDegrees - kBarMinTiltDeg) / (kBarMaxTiltDeg - kBarMinTiltDeg)};
}

double wheelRadius(std::span<const double> params) {
  const double p = params.empty() ? 0.5 : std::clamp(params[0], 0.0, 1.0);
  return kWheelMinRadius + p * (kWheelMaxRadius - kWheelMinRadius);
}

double wheelNormalised(double radiusMetres) {
  return (radiusMetres - kWheelMinRadius) / (kWheelMaxRadius - kWheelMinRadius);
}

PartGeometry partGeometry(PartType type, std::span<const double> params, BodyModel model) {
  return model == BodyModel::Recolab3 ? detail::recolab3PartGeometry(type, params)
                                      : robogenPartGeometry(type, params);
}

Assembly assemble(const Body& body) {
  Assembly a;
  a.model = body.model;
  assembleInto(body.model, body.root, Isometry3d::Identity(), -1, 0, 0, a.parts);
  return a;
}

OrientedBox placedBox(const PlacedPart& part, const Box& b) {
  // All joints are at zero, so every link frame coincides with the part frame.
  return {part.pose * b.center, part.pose.linear() * b.axes, b.halfExtents};
}

std::vector<OrientedBox> placedBoxes(const PlacedPart& part) {
  std::vector<OrientedBox> out;
  for (const auto& link : part.geometry.links) {
    for (const auto& b : link.boxes) out.push_back(placedBox(part, b));
  }
  return out;
}

double Assembly::minZ() const {
  double z = 0.0;
  bool first = true;
  for (const auto& p : parts) {
    for (const auto& b : placedBoxes(p)) {
      const double ez = b.axes.row(2).cwiseAbs().dot(b.halfExtents);
      z = first ? b.center.z() - ez : std::min(z, b.center.z() - ez);
      first = false;
    }
  }
  return z;
}

double Assembly::mass() const {
  double m = 0.0;
  for (const auto& p : parts) {
    for (const auto& l : p.geometry.links) m += l.mass();
  }
  return m;
}

double Assembly::footprintRadius() const {
  double r = 0.0;
  for (const auto& p : parts) {
    for (const auto& b : placedBoxes(p)) {
      for (const auto& c : corners(b)) r = std::max(r, std::hypot(c.x(), c.y()));
    }
  }
  return r;
}

bool overlaps(const OrientedBox& a, const OrientedBox& b, double tolerance) {
  const Vector3d d = b.center - a.center;
  // Separated along `axis` (unit) if the projected distance exceeds the summed projected radii.
  auto separated = [&](const Vector3d& axis) {
    const double ra = (a.axes.transpose() * axis).cwiseAbs().dot(a.halfExtents);
    const double rb = (b.axes.transpose() * axis).cwiseAbs().dot(b.halfExtents);
    return std::abs(d.dot(axis)) >= ra + rb - tolerance;
  };
  for (int i = 0; i < 3; ++i) {
    if (separated(a.axes.col(i)) || separated(b.axes.col(i))) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Vector3d axis = a.axes.col(i).cross(b.axes.col(j));
      const double n = axis.norm();
      if (n < kParallelEps) continue;
      if (separated(axis / n)) return false;
    }
  }
  return true;
}

std::optional<std::string> findOverlap(const Assembly& assembly) {
  struct PartBoxes {
    std::vector<OrientedBox> boxes;
    std::vector<double> radii;
    Vector3d center = Vector3d::Zero();
    double radius = 0.0;
  };
  const bool robogen = assembly.model == BodyModel::Robogen;
  std::vector<PartBoxes> parts;
  parts.reserve(assembly.parts.size());
  for (const auto& p : assembly.parts) {
    PartBoxes pb;
    pb.boxes = placedBoxes(p);
    for (const auto& b : pb.boxes) pb.center += b.center;
    if (!pb.boxes.empty()) pb.center /= static_cast<double>(pb.boxes.size());
    for (const auto& b : pb.boxes) {
      pb.radii.push_back(boxRadius(b));
      pb.radius = std::max(pb.radius, (b.center - pb.center).norm() + pb.radii.back());
    }
    parts.push_back(std::move(pb));
  }
  // Recolab3: every pair of distinct parts, parent and child included (they only touch at the shared slot
  // face, which the SAT tolerance does not count). Robogen: RoboGen's body verifier (src/evolution/engine/
  // BodyVerifier.cpp), whose parts overlap their parents by design: a part and its parent never count.
  // Every other pair of parts does, even when both end up welded into one rigid body in the simulator
  // (e.g. two bricks of different branches landing on each other): RoboGen skips only geoms joined directly
  // by a joint, and its parts are joined only to their parents and children.
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = i + 1; j < parts.size(); ++j) {
      if (robogen && (assembly.parts[j].parentIndex == static_cast<int>(i) ||
                      assembly.parts[i].parentIndex == static_cast<int>(j)))
        continue;
      const PartBoxes& a = parts[i];
      const PartBoxes& b = parts[j];
      if ((a.center - b.center).norm() >= a.radius + b.radius) continue;
      for (std::size_t u = 0; u < a.boxes.size(); ++u) {
        for (std::size_t v = 0; v < b.boxes.size(); ++v) {
          if ((a.boxes[u].center - b.boxes[v].center).norm() >= a.radii[u] + b.radii[v]) continue;
          if (overlaps(a.boxes[u], b.boxes[v])) {
            return "parts '" + assembly.parts[i].node->id + "' and '" + assembly.parts[j].node->id +
                   "' intersect";
          }
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace recolab::body
