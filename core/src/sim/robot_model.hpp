// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The physics model of a robot, before Bullet sees it: rigidly connected links merged into rigid bodies
// (one per hinge side), each with its boxes, mass and principal inertia, plus the hinge joints between
// them, the sensor frames and the link frames for replay. Pure Eigen, so it can be checked on its own.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/body/parts.hpp"

namespace recolab::sim::detail {

/// One collision box in its body's frame.
struct ModelBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< box centre and axes in the body frame
  Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();   ///< m
  int part = 0;           ///< index of the part it belongs to (assembly order)
  bool cylinder = false;  ///< a cylinder along the box's x: half length halfExtents.x(), radius .y()
};

/// One rigid body: every link welded together between hinges.
struct ModelBody {
  std::string label;  ///< id of the first part in it (for error messages)
  std::vector<ModelBox> boxes;
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  ///< principal moments, kg·m²
  Eigen::Isometry3d pose =
      Eigen::Isometry3d::Identity();  ///< body frame (COM, principal axes) in the robot frame
};

/// A hinge between two bodies. Both frames coincide in the assembled robot (joint angle 0); their +z is the
/// hinge axis.
struct ModelJoint {
  int bodyA = 0, bodyB = 0;  ///< parent side, child side
  Eigen::Isometry3d frameA = Eigen::Isometry3d::Identity(), frameB = Eigen::Isometry3d::Identity();
  bool active = false;    ///< motor-driven (else free)
  bool rotation = false;  ///< its motor is a rotational one (velocity-driven), not a servo
  std::string partId;
};

/// Where a part's link sits (for link poses), or a sensor's frame, relative to its body.
struct ModelFrame {
  int body = 0;
  Eigen::Isometry3d inBody = Eigen::Isometry3d::Identity();
};

struct ModelSensor {
  body::PartType type = body::PartType::IrSensor;
  ModelFrame frame;  ///< +x is the look direction
  std::string partId;
  int part = 0;  ///< assembly index of the sensor part (its own boxes never occlude it)
};

struct RobotModel {
  std::vector<ModelBody> bodies;     ///< bodies[0] holds the core
  std::vector<ModelJoint> joints;    ///< in part pre-order
  std::vector<int> motorJoints;      ///< joint index of each motor output (IoLayout order)
  std::vector<ModelFrame> links;     ///< every link of every part, in assembly order (part, link)
  std::vector<ModelSensor> sensors;  ///< IoLayout order
  ModelFrame core;                   ///< the core part's frame (IMU)
  bool hasImu = true;                ///< the core carries the IMU (not a CoreComponentNoIMU)
  double minZ = 0.0;                 ///< lowest point of any box in the robot frame, m
  double mass = 0.0;                 ///< total, kg
  bool robogenFloat = false;         ///< built at RoboGen's float poses (PoseSource::RobogenFloat applied)
};

/// Where buildRobotModel takes the parts' poses from (SimConfig::partPlacement).
enum class PoseSource {
  /// body::assemble's exact (double-precision) layout: physics revision 8 and earlier.
  Assembly,
  /// RoboGen's own single-precision build (body::robogenBuildPoses, in the order of
  /// Body::robogenPartOrder): every box and every hinge pivot and axis where RoboGen has them at t = 0, up
  /// to 3 mm (the ends of long hinge chains of large robots; 0.25 mm over RoboGen's recorded robots) and
  /// ~1e-5 rad off the exact layout. Masses, sizes, the hinges' sense and everything else stay the exact
  /// layout's. Bodies whose RoboGen build is not emulated (body::robogenBuildEmulated: the rotational parts,
  /// the Recolab3 model) get the Assembly poses. Physics revision 10.
  RobogenFloat,
  /// RobogenFloat where every box centre and hinge pivot is within 1 mm of the exact layout, else Assembly
  /// (with a note): physics revision 9.
  RobogenFloatCapped,
};

/// Builds the model; throws recolab::Error if the body cannot be simulated (bad tree, non-finite parameter
/// or geometry, a body without mass).
RobotModel buildRobotModel(const body::Body& body, PoseSource poses);

}  // namespace recolab::sim::detail
