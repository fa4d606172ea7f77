// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file RoboGen's own build of a robot, emulated operation by operation: where RoboGen (lis-epfl/robogen
/// 8b710b9, ENFORCE_PLANAR, racing scenario, flat terrain, start (0, 0) at azimuth 0) has every ODE body,
/// every geom and every hinge frame at t = 0, before the first step, with RoboGen's float roundings.
///
/// RoboGen builds in single precision at large coordinates (part i is created at (200 i, 200 i, 200) m and
/// moved into place with osg::Vec3 float arithmetic, osg::Quat double), connects the parts twice (at build
/// time, far out, and again after Scenario::init's rotateRobot, near the origin), places the robot 2 mm
/// above the ground and finally merges every fixed connection into composite ODE bodies. The first pass
/// rounds every ODE body of a part separately at up to 200 n m, which freezes a distortion of up to
/// ~0.25 mm into multi-body parts (hinges); ReCoLab's double build (body::assemble) has none of it. This
/// function reproduces the distortion: floats where RoboGen has floats, doubles where ODE and osg::Quat
/// have doubles, in RoboGen's order (docs/fidelity.md, "RoboGen's float build").
///
/// Checked against RoboGen's recorded geometry (tests/data/robogen/<robot>/geom-precise.txt); from physics
/// revision 9 both engines build a Robogen body's parts at these poses (sim.partPlacement "robogen",
/// sim/robot_model.cpp).

#include <array>
#include <span>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"

namespace recolab::body {

struct RobogenPose {
  std::array<double, 3> position{};
  std::array<double, 4> attitude{0, 0, 0, 1};  ///< quaternion x, y, z, w (osg's order)
};

/// One geom (RoboGen SimpleBody) of a part, in RoboGen's order: the part's bodies by RoboGen's body id
/// (CoreComponent: the box; hinges: slot A, slot B, frame / connection A, servo / connection B;
/// ParametricJoint: slot A, slot B, bar, fixed bar, cylinder; sensors: base, platform[, cylinder]).
struct RobogenGeom {
  std::string partId;
  int index = 0;                 ///< RoboGen's body id within the part
  RobogenPose pose;              ///< world pose of the geom (dGeomGetPosition / dGeomGetQuaternion)
  int odeBody = 0;               ///< index into RobogenBuild::odeBodies of the ODE body it is on
  bool box = true;               ///< box (else cylinder)
  std::array<double, 3> size{};  ///< box lengths, or {radius, length, 0} for a cylinder
  double mass = 0;               ///< kg
};

/// One hinge joint as ODE holds it at t = 0: the anchor as stored relative to each of its two bodies
/// (dJointGetHingeAnchor / dJointGetHingeAnchor2; equal unless the joint starts violated) and the axis
/// relative to each body, in world coordinates.
struct RobogenHinge {
  std::string partId;        ///< the ActiveHinge / PassiveHinge part
  int body1 = 0, body2 = 0;  ///< indices into RobogenBuild::odeBodies
  std::array<double, 3> anchor1{}, anchor2{}, axis1{}, axis2{};
};

struct RobogenBuild {
  std::vector<RobogenGeom> geoms;      ///< parts in RoboGen's part order, each part's geoms by body id
  std::vector<RobogenPose> odeBodies;  ///< the live ODE bodies (composites: centre of mass, attitude)
  std::vector<RobogenHinge> hinges;    ///< in creation order (RoboGen's part order)
};

/// RoboGen's t = 0 build of `body` (model Robogen; the part types Core, CoreNoImu, FixedBrick,
/// ParametricJoint, ActiveHinge, PassiveHinge, LightSensor, IrSensor; throws recolab::Error for the
/// rotational parts and the Recolab3 model). `partOrder` is the order of RoboGen's part list (the ids of
/// every part; RoboGen creates part i at (200 i, 200 i, 200) m, so the roundings depend on it); empty means
/// the order ReCoLab's RoboGen export writes (preorder). Children are connected in the order of
/// BodyNode::children, as RoboGen's breadth-first search takes the connections in file order.
RobogenBuild robogenBuildPoses(const Body& body, std::span<const std::string> partOrder = {});

/// Whether robogenBuildPoses builds `body`: a Robogen-model body of the part types it emulates (not the
/// rotational parts).
bool robogenBuildEmulated(const Body& body);

/// The part order RoboGen builds `body` in: Body::robogenPartOrder while it lists exactly the body's part ids
/// (the RoboGen file it was read from), else the pre-order, which ReCoLab's RoboGen export writes.
std::vector<std::string> robogenPartOrder(const Body& body);

}  // namespace recolab::body
