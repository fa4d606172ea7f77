// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Geometry of parts and of an assembled body, from the parts table. Shared by the overlap check,
/// the simulator, the CAD export and the 3D view, so all of them see the same robot.
///
/// Frames: a part's frame has its origin where the part touches its parent, +x pointing away from the
/// parent; the core's frame is at its centre. A child slot frame has its origin at that contact point and
/// +x pointing out of the part (for the Robogen model +y is RoboGen's slot reference direction); where a
/// child sits in it follows the body's model (geometry.cpp).

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "recolab/body/body.hpp"

namespace recolab::body {

/// A box in a link's frame (a part is a union of boxes). Boxes are axis-aligned in the link frame except
/// the tilted bar of a parametric joint and a wheg's spokes: `axes` holds the box axes as columns (identity
/// for axis-aligned boxes), so consumers must apply it (world rotation = linkRotation * axes).
///
/// A `cylinder` is a true cylinder along the box's first axis, half length halfExtents.x() and radius
/// halfExtents.y() (== z): the wheels, the passive wheel's axle and the wheg's hub, which roll. The small
/// cylinders of the parametric joint and the light sensor stay boxes (RoboGen's are cylinders too; they
/// hardly ever touch anything).
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
  double mass = 0.0;                                   ///< kg
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< box axes (columns) in the link frame
  bool cylinder = false;
};

/// A rigid piece of a part: one rigid body in simulation. Its frame coincides with the part frame at
/// joint angle zero.
struct Link {
  std::vector<Box> boxes;
  double mass() const;
};

/// The geometry of one part with its parameters applied.
struct PartGeometry {
  std::vector<Link> links;  ///< 1 link, or 2 for hinges, rotators and wheels (link 0 on the parent side)
  bool hasJoint = false;    ///< links[0] and links[1] are joined by a hinge
  Eigen::Vector3d jointPivot = Eigen::Vector3d::Zero();           ///< in the part frame
  Eigen::Vector3d jointAxis = Eigen::Vector3d::UnitY();           ///< unit, in the part frame
  std::vector<Eigen::Isometry3d> childSlots;                      ///< child slot frames in the part frame
  std::vector<int> childSlotLink;                                 ///< which link carries each child slot
  Eigen::Isometry3d sensorFrame = Eigen::Isometry3d::Identity();  ///< sensors: +x is the look direction
};

/// Geometry of a part type with normalised parameters (size partSpec(type).paramCount), as `model` builds it.
PartGeometry partGeometry(PartType type, std::span<const double> params,
                          BodyModel model = BodyModel::Robogen);

/// The physical parameters a parametric joint's normalised values stand for.
struct BarParams {
  double length;   ///< m
  double tiltRad;  ///< rad
};
BarParams barParams(std::span<const double> params);
/// The normalised parameters of a bar of `lengthMetres` and `tiltDegrees` (RoboGen's units); values outside
/// [0, 1] mean the length or tilt is outside RoboGen's range.
std::array<double, 2> barNormalised(double lengthMetres, double tiltDegrees);

/// Wheels and whegs: their one parameter is the radius.
inline bool isWheel(PartType t) {
  return t == PartType::PassiveWheel || t == PartType::ActiveWheel || t == PartType::ActiveWheg;
}
/// The radius (m) a wheel's or wheg's normalised parameter stands for, and back (RoboGen's 0.03-0.08 m).
double wheelRadius(std::span<const double> params);
double wheelNormalised(double radiusMetres);

/// One part placed in the robot frame (core at the origin, all joints at zero).
struct PlacedPart {
  const BodyNode* node = nullptr;
  int index = 0;                                           ///< position in pre-order
  int parentIndex = -1;                                    ///< -1 for the core
  int parentLink = 0;                                      ///< link of the parent this part hangs from
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< part frame in the robot frame
  PartGeometry geometry;
};

/// The assembled body in pre-order. Holds pointers into `body`: keep the Body alive.
struct Assembly {
  std::vector<PlacedPart> parts;
  BodyModel model = BodyModel::Robogen;  ///< how it was built
  /// Lowest z of any box in the robot frame (to place the robot on the floor).
  double minZ() const;
  /// Total mass, kg.
  double mass() const;
  /// Radius of the smallest circle about the core (in the x-y plane) containing every box: the robot's
  /// footprint radius used to inflate obstacles for A*.
  double footprintRadius() const;
};
Assembly assemble(const Body& body);

/// World-frame corners-free representation of a box for overlap tests.
struct OrientedBox {
  Eigen::Vector3d center;
  Eigen::Matrix3d axes;  ///< columns are the box axes
  Eigen::Vector3d halfExtents;
};
/// `box` of `part` in the robot frame (all joints at zero).
OrientedBox placedBox(const PlacedPart& part, const Box& box);
/// Every box of `part` in the robot frame, link by link.
std::vector<OrientedBox> placedBoxes(const PlacedPart& part);

/// Separating-axis test; boxes that only touch (within `tolerance`, m) do not count as overlapping.
bool overlaps(const OrientedBox& a, const OrientedBox& b, double tolerance = 1e-4);

/// The first pair of parts that intersect, as a human-readable reason, or nullopt. For the Robogen model
/// this is RoboGen's body verifier: a part never intersects its parent or its children (RoboGen's parts
/// overlap their parents by design); any other two parts do.
std::optional<std::string> findOverlap(const Assembly& assembly);

}  // namespace recolab::body
