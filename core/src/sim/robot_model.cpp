// SPDX-License-Identifier: GPL-3.0-or-later
// Merging links into rigid bodies. A hinge is the only thing that lets two pieces of a robot move relative
// to each other, so every other connection is welded: the core, bricks, bars, sensors and the parent-side
// link of a hinge all end up in one body (with a compound of boxes), which is what makes the simulator fast.

#include "robot_model.hpp"

#include <Eigen/Eigenvalues>
#include <climits>
#include <cmath>
#include <limits>

#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"

namespace recolab::sim::detail {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Principal moments below this fraction of the largest are raised to it: a body made of one thin plate
// would otherwise have a near-singular inertia that Bullet integrates badly.
constexpr double kMinInertiaRatio = 1e-3;

bool finite(const Vector3d& v) {
  return v.allFinite();
}

// A box in the robot frame.
struct RobotBox {
  Isometry3d pose = Isometry3d::Identity();
  Vector3d halfExtents = Vector3d::Zero();
  double mass = 0.0;
  int part = 0;
  bool cylinder = false;  // along the box's x
};

// A frame whose +z is `axis` (unit) at `origin`, with +x as close as possible to `hint`.
Isometry3d axisFrame(const Vector3d& origin, const Vector3d& axis, const Vector3d& hint) {
  Vector3d z = axis.normalized();
  Vector3d x = hint - hint.dot(z) * z;
  if (x.norm() < 1e-6) x = z.unitOrthogonal();
  x.normalize();
  Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  Isometry3d f = Isometry3d::Identity();
  f.linear() = r;
  f.translation() = origin;
  return f;
}

// Mass, centre of mass and principal frame of a set of boxes (robot frame).
void massProperties(const std::vector<RobotBox>& boxes, ModelBody& out) {
  double m = 0.0;
  Vector3d com = Vector3d::Zero();
  for (const auto& b : boxes) {
    m += b.mass;
    com += b.mass * b.pose.translation();
  }
  if (!(m > 0.0)) throw Error("robot part '" + out.label + "' and the parts welded to it have no mass");
  com /= m;
  Matrix3d inertia = Matrix3d::Zero();
  for (const auto& b : boxes) {
    const Vector3d h = b.halfExtents;
    // A solid cylinder along x (ODE's dMassSetCylinderTotal): m r²/2 about its axis, m (r²/4 + L²/12)
    // across it, with L = 2 h.x.
    const Vector3d local = b.cylinder ? Vector3d{b.mass * h.y() * h.y() / 2.0,
                                                 b.mass * (h.y() * h.y() / 4.0 + h.x() * h.x() / 3.0),
                                                 b.mass * (h.y() * h.y() / 4.0 + h.x() * h.x() / 3.0)}
                                      : Vector3d{b.mass / 3.0 * (h.y() * h.y() + h.z() * h.z()),
                                                 b.mass / 3.0 * (h.x() * h.x() + h.z() * h.z()),
                                                 b.mass / 3.0 * (h.x() * h.x() + h.y() * h.y())};
    const Matrix3d r = b.pose.linear();
    const Vector3d d = b.pose.translation() - com;
    inertia += r * local.asDiagonal() * r.transpose() +
               b.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig(inertia);
  Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  Vector3d moments = eig.eigenvalues();
  const double floor = kMinInertiaRatio * moments.maxCoeff();
  for (int i = 0; i < 3; ++i) moments[i] = std::max(moments[i], floor);
  out.mass = m;
  out.inertia = moments;
  out.pose = Isometry3d::Identity();
  out.pose.linear() = axes;
  out.pose.translation() = com;
  const Isometry3d inv = out.pose.inverse();
  for (const auto& b : boxes) out.boxes.push_back({inv * b.pose, b.halfExtents, b.part, b.cylinder});
}

}  // namespace

RobotModel buildRobotModel(const body::Body& body) {
  body::BodyConstraints structural;
  structural.maxSensors = structural.maxMotors = INT_MAX;
  structural.checkOverlap = false;
  if (auto reason = body::checkBody(body, structural)) throw Error("cannot simulate this robot: " + *reason);

  const body::Assembly assembly = body::assemble(body);
  RobotModel model;
  std::vector<std::vector<RobotBox>> bodyBoxes;
  std::vector<std::vector<int>> linkBody(assembly.parts.size());  // [part][link] -> body
  struct PendingJoint {
    int bodyA, bodyB;
    Isometry3d frame;
    bool active;
    bool rotation;
    std::string partId;
  };
  std::vector<PendingJoint> joints;
  auto newBody = [&](const std::string& label) {
    model.bodies.push_back({});
    model.bodies.back().label = label;
    bodyBoxes.emplace_back();
    return static_cast<int>(model.bodies.size()) - 1;
  };

  for (const auto& part : assembly.parts) {
    const auto& g = part.geometry;
    const std::string& id = part.node->id;
    const int self = part.index;
    const int base =
        part.parentIndex < 0
            ? newBody(id)
            : linkBody[static_cast<std::size_t>(part.parentIndex)][static_cast<std::size_t>(part.parentLink)];
    auto& links = linkBody[static_cast<std::size_t>(self)];
    links.push_back(base);
    if (g.hasJoint) {
      const int child = newBody(id);
      links.push_back(child);
      const Vector3d pivot = part.pose * g.jointPivot;
      const Vector3d axis = part.pose.linear() * g.jointAxis;
      if (!finite(pivot) || !finite(axis) || axis.norm() < 1e-9)
        throw Error("cannot simulate this robot: part '" + id + "' has a degenerate hinge");
      joints.push_back({base, child, axisFrame(pivot, axis, part.pose.linear().col(0)),
                        body::isMotor(part.node->type), body::isRotationMotor(part.node->type), id});
    }
    for (std::size_t l = 0; l < g.links.size() && l < links.size(); ++l) {
      for (const auto& b : g.links[l].boxes) {
        RobotBox rb;
        rb.pose.linear() = part.pose.linear() * b.axes;
        rb.pose.translation() = part.pose * b.center;
        rb.halfExtents = b.halfExtents;
        rb.mass = b.mass;
        rb.part = self;
        rb.cylinder = b.cylinder;
        if (!rb.pose.matrix().allFinite() || !finite(rb.halfExtents) || !std::isfinite(rb.mass) ||
            rb.mass < 0 || rb.halfExtents.minCoeff() <= 0.0)
          throw Error("cannot simulate this robot: part '" + id + "' has non-finite or empty geometry");
        bodyBoxes[static_cast<std::size_t>(links[l])].push_back(rb);
      }
    }
  }

  // Mass properties and the lowest point (every box corner, robot frame).
  model.minZ = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    massProperties(bodyBoxes[i], model.bodies[i]);
    model.mass += model.bodies[i].mass;
    for (const auto& b : bodyBoxes[i]) {
      const Vector3d up = b.pose.linear().row(2).transpose();  // world z in the box's axes
      const double ez = b.cylinder ? std::abs(up.x()) * b.halfExtents.x() +
                                         b.halfExtents.y() * std::sqrt(std::max(0.0, 1.0 - up.x() * up.x()))
                                   : up.cwiseAbs().dot(b.halfExtents);
      model.minZ = std::min(model.minZ, b.pose.translation().z() - ez);
    }
  }

  // Frames relative to bodies.
  auto inBody = [&](int bodyIndex, const Isometry3d& robotFrame) {
    return ModelFrame{bodyIndex,
                      model.bodies[static_cast<std::size_t>(bodyIndex)].pose.inverse() * robotFrame};
  };
  for (const auto& j : joints) {
    ModelJoint mj;
    mj.bodyA = j.bodyA;
    mj.bodyB = j.bodyB;
    mj.frameA = inBody(j.bodyA, j.frame).inBody;
    mj.frameB = inBody(j.bodyB, j.frame).inBody;
    mj.active = j.active;
    mj.rotation = j.rotation;
    mj.partId = j.partId;
    if (mj.active) model.motorJoints.push_back(static_cast<int>(model.joints.size()));
    model.joints.push_back(mj);
  }
  for (const auto& part : assembly.parts) {
    const auto& links = linkBody[static_cast<std::size_t>(part.index)];
    for (std::size_t l = 0; l < part.geometry.links.size(); ++l) {
      model.links.push_back(inBody(links[std::min(l, links.size() - 1)], part.pose));
    }
    if (body::isSensor(part.node->type)) {
      model.sensors.push_back({part.node->type, inBody(links[0], part.pose * part.geometry.sensorFrame),
                               part.node->id, part.index});
    }
  }
  model.core = inBody(0, Isometry3d::Identity());
  model.hasImu = body.root.type == body::PartType::Core;
  return model;
}

}  // namespace recolab::sim::detail
