// Geometry of parts and assembled bodies, built from the dims table in parts.hpp.
//
// Layout chosen for each part (part frame: origin at the centre of the face touching the parent, +x away
// from the parent, +z up; the core's frame is at its centre). t = slot plate thickness (1.5 mm),
// w = slot plate edge (34 mm).
// - Core: one 41 x 41 x 35.5 mm box centred at the origin; child slots 0..3 on the faces +x, +y, -x, -y
//   (slot i is the +x slot turned by i quarter turns about +z).
// - Fixed brick: the same box with its parent face at x = 0 (centre at x = 20.5 mm); slots 0: +x face,
//   1: +y face, 2: -y face.
// - Active hinge: link 0 = parent slot plate (x in [0, t]) + frame 20.5 x 36 x 13 mm (x in [t, t+20.5]);
//   pivot at the far end of the frame, axis +y; link 1 = servo 27.5 x 36.5 x 16.25 mm + child slot plate.
//   Child slot at x = 2t + 48 mm = 51 mm.
// - Passive hinge: link 0 = slot plate + leaf 20.5 x 20 x 2 mm; pivot at the end of the leaf, axis +y;
//   link 1 = second leaf + child slot plate. Child slot at x = 2t + 41 mm = 44 mm.
// - Parametric joint (one link, no joint): slot plate, then a knuckle cube of edge 2r (r = bar radius,
//   5 mm) centred at k = (t + r, 0, 0), then the bar (boxed cylinder, length L from param 0 in
//   [0.02, 0.10] m) starting at k and turned by the tilt (param 1 in [-90, 90] deg) about +y
//   (right-handed: positive tilt points the bar down), then a child slot plate; the child slot is at
//   k + R_y(tilt) (L + t, 0, 0). Starting the bar at the (untilted) knuckle keeps a fully tilted bar
//   outside the parent.
// - Light sensor: boxed cylinder r 4 mm, h 6 mm along +x; IR sensor: box 5.5 x 23.3 x 23 mm. Both look
//   along +x of the part frame; the sensor frame sits on the outer face.
// Masses come from the dims table and are split over the boxes as listed.

#include "recolab/body/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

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

Box box(const Vector3d& center, const Vector3d& size, double mass,
        const Matrix3d& axes = Matrix3d::Identity()) {
  Box b;
  b.center = center;
  b.halfExtents = 0.5 * size;
  b.mass = mass;
  b.axes = axes;
  return b;
}

Isometry3d frame(const Vector3d& origin, double yawRad) {
  Isometry3d f = Isometry3d::Identity();
  f.translate(origin);
  f.rotate(Eigen::AngleAxisd(yawRad, Vector3d::UnitZ()));
  return f;
}

Vector3d slotPlateSize() {
  return {kSlotThickness, kSlotWidth, kSlotWidth};
}

PartGeometry coreGeometry() {
  PartGeometry g;
  g.links.push_back({{box(Vector3d::Zero(), {kBrickSize, kBrickSize, kBrickHeight}, kCoreMass)}});
  for (int i = 0; i < 4; ++i) {
    const double yaw = i * kQuarterTurn;
    g.childSlots.push_back(
        frame(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Vector3d(kBrickSize / 2, 0, 0), yaw));
    g.childSlotLink.push_back(0);
  }
  return g;
}

PartGeometry brickGeometry() {
  PartGeometry g;
  const double h = kBrickSize / 2;
  g.links.push_back({{box({h, 0, 0}, {kBrickSize, kBrickSize, kBrickHeight}, kBrickMass)}});
  g.childSlots = {frame({kBrickSize, 0, 0}, 0.0), frame({h, h, 0}, kQuarterTurn),
                  frame({h, -h, 0}, -kQuarterTurn)};
  g.childSlotLink = {0, 0, 0};
  return g;
}

PartGeometry activeHingeGeometry() {
  PartGeometry g;
  const double t = kSlotThickness;
  const double pivot = t + kFrameLength;
  const double end = pivot + kServoLength + t;
  g.links.push_back(
      {{box({t / 2, 0, 0}, slotPlateSize(), kHingeSlotMass),
        box({t + kFrameLength / 2, 0, 0}, {kFrameLength, kFrameWidth, kFrameHeight}, kFrameMass)}});
  g.links.push_back(
      {{box({pivot + kServoLength / 2, 0, 0}, {kServoLength, kServoWidth, kServoHeight}, kServoMass),
        box({end - t / 2, 0, 0}, slotPlateSize(), kHingeSlotMass)}});
  g.hasJoint = true;
  g.jointPivot = {pivot, 0, 0};
  g.jointAxis = Vector3d::UnitY();
  g.childSlots = {frame({end, 0, 0}, 0.0)};
  g.childSlotLink = {1};
  return g;
}

PartGeometry passiveHingeGeometry() {
  PartGeometry g;
  const double t = kSlotThickness;
  const double l = kPassiveLeafLength;
  const Vector3d leaf{l, kPassiveLeafWidth, kPassiveLeafThickness};
  const double pivot = t + l;
  const double end = pivot + l + t;
  g.links.push_back({{box({t / 2, 0, 0}, slotPlateSize(), kHingeSlotMass),
                      box({t + l / 2, 0, 0}, leaf, kPassiveLeafMass)}});
  g.links.push_back({{box({pivot + l / 2, 0, 0}, leaf, kPassiveLeafMass),
                      box({end - t / 2, 0, 0}, slotPlateSize(), kHingeSlotMass)}});
  g.hasJoint = true;
  g.jointPivot = {pivot, 0, 0};
  g.jointAxis = Vector3d::UnitY();
  g.childSlots = {frame({end, 0, 0}, 0.0)};
  g.childSlotLink = {1};
  return g;
}

PartGeometry parametricGeometry(std::span<const double> params) {
  const BarParams bp = barParams(params);
  const double t = kSlotThickness;
  const double r = kBarRadius;
  const Matrix3d rot = Eigen::AngleAxisd(bp.tiltRad, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d knuckle{t + r, 0, 0};
  PartGeometry g;
  Link link;
  link.boxes.push_back(box({t / 2, 0, 0}, slotPlateSize(), kBarSlotMass));
  link.boxes.push_back(box(knuckle, {2 * r, 2 * r, 2 * r},
                           kBarMassPerMetre * 2 * r));  // not tilted: stays clear of the parent
  link.boxes.push_back(box(knuckle + rot * Vector3d(bp.length / 2, 0, 0), {bp.length, 2 * r, 2 * r},
                           kBarMassPerMetre * bp.length, rot));
  link.boxes.push_back(
      box(knuckle + rot * Vector3d(bp.length + t / 2, 0, 0), slotPlateSize(), kBarSlotMass, rot));
  g.links.push_back(std::move(link));
  Isometry3d slot = Isometry3d::Identity();
  slot.translate(knuckle + rot * Vector3d(bp.length + t, 0, 0));
  slot.rotate(rot);
  g.childSlots = {slot};
  g.childSlotLink = {0};
  return g;
}

PartGeometry sensorGeometry(const Vector3d& size, double mass) {
  PartGeometry g;
  g.links.push_back({{box({size.x() / 2, 0, 0}, size, mass)}});
  g.sensorFrame = Isometry3d::Identity();
  g.sensorFrame.translate(Vector3d(size.x(), 0, 0));
  return g;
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

void assembleInto(const BodyNode& node, const Isometry3d& pose, int parentIndex, int parentLink,
                  std::vector<PlacedPart>& out) {
  PlacedPart p;
  p.node = &node;
  p.index = static_cast<int>(out.size());
  p.parentIndex = parentIndex;
  p.parentLink = parentLink;
  p.pose = pose;
  p.geometry = partGeometry(node.type, node.params);
  out.push_back(std::move(p));
  const int self = static_cast<int>(out.size()) - 1;
  std::vector<const BodyNode*> kids;
  for (const auto& c : node.children) kids.push_back(&c);
  std::stable_sort(kids.begin(), kids.end(),
                   [](const BodyNode* a, const BodyNode* b) { return a->parentSlot < b->parentSlot; });
  for (const BodyNode* c : kids) {
    // Copy what we need: `out` may reallocate while recursing.
    const PartGeometry& g = out[static_cast<std::size_t>(self)].geometry;
    const auto slot = static_cast<std::size_t>(c->parentSlot);
    if (slot >= g.childSlots.size()) continue;  // invalid tree; checkBody reports it
    const Isometry3d childPose =
        out[static_cast<std::size_t>(self)].pose * childFrame(g, c->parentSlot, c->orientation);
    const int link = g.childSlotLink[slot];
    assembleInto(*c, childPose, self, link, out);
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

PartGeometry partGeometry(PartType type, std::span<const double> params) {
  switch (type) {
    case PartType::Core:
      return coreGeometry();
    case PartType::FixedBrick:
      return brickGeometry();
    case PartType::ParametricJoint:
      return parametricGeometry(params);
    case PartType::ActiveHinge:
      return activeHingeGeometry();
    case PartType::PassiveHinge:
      return passiveHingeGeometry();
    case PartType::LightSensor:
      return sensorGeometry({kLightSensorHeight, 2 * kLightSensorRadius, 2 * kLightSensorRadius},
                            kLightSensorMass);
    case PartType::IrSensor:
      return sensorGeometry({kIrSensorX, kIrSensorY, kIrSensorZ}, kIrSensorMass);
  }
  return coreGeometry();  // unreachable for valid enum values
}

Eigen::Isometry3d childFrame(const PartGeometry& g, int slot, int orientation) {
  Isometry3d f = g.childSlots.at(static_cast<std::size_t>(slot));
  f.rotate(Eigen::AngleAxisd(orientation * kQuarterTurn, Vector3d::UnitX()));
  return f;
}

Assembly assemble(const Body& body) {
  Assembly a;
  assembleInto(body.root, Isometry3d::Identity(), -1, 0, a.parts);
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
  // Every pair of distinct parts, parent and child included: they only touch at the shared slot face,
  // which the SAT tolerance does not count, so a child folding back into its parent is still caught.
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (std::size_t j = i + 1; j < parts.size(); ++j) {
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
