// SPDX-License-Identifier: GPL-3.0-or-later
// The Recolab3 body model (physics revisions 1-3): ReCoLab's earlier part layouts and orientation rule,
// kept so that runs stored with those revisions resume exactly. New bodies use the RoboGen build
// (geometry.cpp).
//
// Layout of each part (part frame: origin at the centre of the face touching the parent, +x away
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

#include <cmath>
#include <numbers>

#include "geometry_detail.hpp"

namespace recolab::body::detail {

namespace {

// The revision-3 dimensions (m, kg), frozen here: the catalogue in parts.hpp now holds RoboGen's.
constexpr double kBrickSize = 0.041, kBrickHeight = 0.0355, kCoreMass = 0.0445, kBrickMass = 0.0102;
constexpr double kSlotWidth = 0.034, kSlotThickness = 0.0015, kHingeSlotMass = 0.002;
constexpr double kServoLength = 0.0275, kServoWidth = 0.0365, kServoHeight = 0.01625, kServoMass = 0.013;
constexpr double kFrameLength = 0.0205, kFrameWidth = 0.036, kFrameHeight = 0.013, kFrameMass = 0.001;
constexpr double kPassiveLeafLength = 0.0205, kPassiveLeafWidth = 0.020, kPassiveLeafThickness = 0.002;
constexpr double kPassiveLeafMass = 0.001;
constexpr double kBarSlotMass = 0.001, kBarMassPerMetre = 0.137, kBarRadius = 0.005;
constexpr double kLightSensorRadius = 0.004, kLightSensorHeight = 0.006, kLightSensorMass = 0.002;
constexpr double kIrSensorX = 0.0055, kIrSensorY = 0.0233, kIrSensorZ = 0.023, kIrSensorMass = 0.002;

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kQuarterTurn = std::numbers::pi / 2.0;

Box box(const Vector3d& center, const Vector3d& size, double mass,
        const Matrix3d& axes = Matrix3d::Identity()) {
  return detail::makeBox(center, size, mass, axes);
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

}  // namespace

PartGeometry recolab3PartGeometry(PartType type, std::span<const double> params) {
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
    case PartType::CoreNoImu:
    case PartType::Rotator:
    case PartType::PassiveWheel:
    case PartType::ActiveWheel:
    case PartType::ActiveWheg:
      break;  // checkBody refuses them in this model
  }
  return coreGeometry();  // unreachable for valid enum values
}

Eigen::Isometry3d recolab3ChildFrame(const PartGeometry& g, int slot, int orientation) {
  Isometry3d f = g.childSlots.at(static_cast<std::size_t>(slot));
  f.rotate(Eigen::AngleAxisd(orientation * kQuarterTurn, Vector3d::UnitX()));
  return f;
}

}  // namespace recolab::body::detail
