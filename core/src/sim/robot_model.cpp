// SPDX-License-Identifier: GPL-3.0-or-later
// Merging links into rigid bodies. A hinge is the only thing that lets two pieces of a robot move relative
// to each other, so every other connection is welded: the core, bricks, bars, sensors and the parent-side
// link of a hinge all end up in one body (with a compound of boxes), which is what makes the simulator fast.

#include "robot_model.hpp"

#include <Eigen/Eigenvalues>
#include <atomic>
#include <climits>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "recolab/body/geometry.hpp"
#include "recolab/body/robogen_build.hpp"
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

// ---- PoseSource::RobogenFloat: ReCoLab's boxes and hinges at RoboGen's float poses ----
//
// Box <-> geom mapping. robogenBuildPoses lists each part's RoboGen geoms by RoboGen body id; ReCoLab's
// partGeometry lists each link's boxes (geometry.cpp). geomOfBox(type)[link][box] is the RoboGen body id of
// ReCoLab's box (the same solid, centre for centre; RoboGen's two small cylinders are boxes in ReCoLab):
//   Core, CoreNoImu, FixedBrick  {{0}}                 the box
//   ActiveHinge                  {{0, 2}, {3, 1}}      slot A, frame | servo, slot B
//   PassiveHinge                 {{0, 2}, {3, 1}}      slot A, connection A | connection B, slot B
//   ParametricJoint              {{0, 3, 4, 2, 1}}     slot A, fixed bar, cylinder, bar, slot B
//   LightSensor                  {{0, 1, 2}}           base, platform, cylinder
//   IrSensor                     {{0, 1}}              base, platform
// A geom's axes need not be the box's (ODE's cylinders lie along their z, RoboGen's boxes may be turned by
// quarter or half turns against ReCoLab's): the box's rotation is the geom's times the signed permutation
// nearest to (geom rotation)^T (box rotation), and the box's extents must match the geom's sizes along it.
// Every pairing is checked (centre within pairingTolerance, rotation within 1e-3 of a signed permutation,
// extents within 1 um); a mismatch is a bug and falls back to the double build with a note.
std::optional<std::vector<std::vector<int>>> geomOfBox(body::PartType t) {
  using body::PartType;
  switch (t) {
    case PartType::Core:
    case PartType::CoreNoImu:
    case PartType::FixedBrick:
      return std::vector<std::vector<int>>{{0}};
    case PartType::ActiveHinge:
    case PartType::PassiveHinge:
      return std::vector<std::vector<int>>{{0, 2}, {3, 1}};
    case PartType::ParametricJoint:
      return std::vector<std::vector<int>>{{0, 3, 4, 2, 1}};
    case PartType::LightSensor:
      return std::vector<std::vector<int>>{{0, 1, 2}};
    case PartType::IrSensor:
      return std::vector<std::vector<int>>{{0, 1}};
    default:
      return std::nullopt;
  }
}

// The float build's poses in ReCoLab's robot frame: RoboGen's world translated (in double) so that the core
// box's centre is at the origin, as in body::assemble; RoboGen's core sits unrotated at (0, 0, z).
struct FloatPoses {
  std::vector<std::vector<std::vector<Isometry3d>>> box;  // [part][link][box], robot frame
  std::vector<std::vector<Isometry3d>> link;              // [part][link]: the part frame moved with the link
  std::vector<Vector3d> pivot, axis;                      // [part], hinges only: robot frame, ReCoLab's sense
};

// How far RoboGen's float build may put a box centre or hinge pivot from the exact layout, m, for a body of
// `parts` parts: 1 mm plus 8 float ulps at the largest coordinate it builds at (part i is created at
// (200 i, 200 i, 200) m, where a float's ulp is 0.49 mm for 21 to 40 parts). Measured over 300 random
// robots of 2 to 30 parts (recolab-cli random --seed 1..300 --parts 2:30, 2026-12-24): up to 3.2 mm (6.5
// ulps), 13 of them over 1 mm, at the ends of long hinge chains; RoboGen's own geometry agrees bit for bit.
// Boxes of one part that a wrong pairing could swap differ in extents or lie 1 cm or more apart.
// (Physics revision 9 took 1 mm for every body, so 4 % of such robots fell back to the exact layout.)
double pairingTolerance(std::size_t parts) {
  const float far = 200.0f * static_cast<float>(std::max<std::size_t>(parts, 1));
  const double ulp = static_cast<double>(std::nextafter(far, 2 * far) - far);
  return 1e-3 + 8 * ulp;
}

Isometry3d isometry(const body::RobogenPose& p) {
  Isometry3d t = Isometry3d::Identity();
  t.linear() =
      Eigen::Quaterniond(p.attitude[3], p.attitude[0], p.attitude[1], p.attitude[2]).toRotationMatrix();
  t.translation() = Vector3d(p.position[0], p.position[1], p.position[2]);
  return t;
}

FloatPoses floatPoses(const body::Body& body, const body::Assembly& assembly, bool capped) {
  const body::RobogenBuild build = body::robogenBuildPoses(body, body::robogenPartOrder(body));
  std::map<std::string, std::vector<const body::RobogenGeom*>> geoms;
  for (const auto& g : build.geoms) geoms[g.partId].push_back(&g);
  std::map<std::string, const body::RobogenHinge*> hinges;
  for (const auto& h : build.hinges) hinges[h.partId] = &h;
  const auto& coreGeoms = geoms[body.root.id];
  if (coreGeoms.empty()) throw Error("no geom for the core");
  const Vector3d shift = -isometry(coreGeoms[0]->pose).translation();
  auto robotFrame = [&](const body::RobogenPose& p) {
    Isometry3d t = isometry(p);
    t.translation() += shift;
    return t;
  };

  FloatPoses out;
  const std::size_t n = assembly.parts.size();
  const double tolerance = capped ? 1e-3 : pairingTolerance(n);
  out.box.resize(n);
  out.link.resize(n);
  out.pivot.assign(n, Vector3d::Zero());
  out.axis.assign(n, Vector3d::Zero());
  for (const auto& part : assembly.parts) {
    const std::string& id = part.node->id;
    const auto map = geomOfBox(part.node->type);
    if (!map) throw Error("part '" + id + "': no box-geom mapping");
    const auto& g = part.geometry;
    const auto& pg = geoms[id];
    std::size_t boxes = 0;
    for (const auto& l : g.links) boxes += l.boxes.size();
    if (map->size() != g.links.size() || pg.size() != boxes)
      throw Error("part '" + id + "': " + std::to_string(boxes) + " boxes but " + std::to_string(pg.size()) +
                  " RoboGen geoms");
    const auto self = static_cast<std::size_t>(part.index);
    for (std::size_t l = 0; l < g.links.size(); ++l) {
      const auto& ids = (*map)[l];
      if (ids.size() != g.links[l].boxes.size()) throw Error("part '" + id + "': box count of a link");
      std::vector<Isometry3d> poses;
      for (std::size_t k = 0; k < ids.size(); ++k) {
        const body::Box& b = g.links[l].boxes[k];
        const body::RobogenGeom& geom = *pg[static_cast<std::size_t>(ids[k])];
        Isometry3d old = Isometry3d::Identity();
        old.linear() = part.pose.linear() * b.axes;
        old.translation() = part.pose * b.center;
        const Isometry3d gp = robotFrame(geom.pose);
        // the signed permutation P nearest to R_geom^T R_box: the box's axis k is the geom's axis perm[k]
        const Matrix3d c = gp.linear().transpose() * old.linear();
        Matrix3d perm = Matrix3d::Zero();
        const Vector3d size = geom.box ? Vector3d(geom.size[0], geom.size[1], geom.size[2])
                                       : Vector3d(2 * geom.size[0], 2 * geom.size[0], geom.size[1]);
        for (int col = 0; col < 3; ++col) {
          int row = 0;
          c.col(col).cwiseAbs().maxCoeff(&row);
          perm(row, col) = c(row, col) > 0 ? 1.0 : -1.0;
          if (std::abs(b.halfExtents[col] - size[row] / 2) > 1e-6)
            throw Error("part '" + id + "' box " + std::to_string(k) + " of link " + std::to_string(l) +
                        ": extents do not match RoboGen geom " + std::to_string(ids[k]));
        }
        if ((c - perm).norm() > 1e-3 || std::abs(perm.determinant() - 1.0) > 1e-9 ||
            (gp.translation() - old.translation()).norm() > tolerance)
          throw Error("part '" + id + "' box " + std::to_string(k) + " of link " + std::to_string(l) +
                      " is not where RoboGen geom " + std::to_string(ids[k]) + " is");
        Isometry3d pose = Isometry3d::Identity();
        pose.linear() = gp.linear() * perm;
        pose.translation() = gp.translation();
        if (k == 0) out.link[self].push_back(pose * old.inverse() * part.pose);
        poses.push_back(pose);
      }
      out.box[self].push_back(std::move(poses));
    }
    if (g.hasJoint) {
      const auto it = hinges.find(id);
      if (it == hinges.end()) throw Error("part '" + id + "': no RoboGen hinge");
      // ReCoLab's parent side is RoboGen's body 1 (the slot-A side): its anchor and axis, in ReCoLab's sense
      const body::RobogenHinge& h = *it->second;
      const Vector3d pivot = Vector3d(h.anchor1[0], h.anchor1[1], h.anchor1[2]) + shift;
      Vector3d axis = Vector3d(h.axis1[0], h.axis1[1], h.axis1[2]).normalized();
      const Vector3d oldAxis = part.pose.linear() * g.jointAxis;
      if (axis.dot(oldAxis) < 0) axis = -axis;
      if ((pivot - part.pose * g.jointPivot).norm() > tolerance ||
          axis.cross(oldAxis.normalized()).norm() > 1e-3)
        throw Error("part '" + id + "': the RoboGen hinge is not where ReCoLab's is");
      out.pivot[self] = pivot;
      out.axis[self] = axis;
    }
  }
  return out;
}

// Said once per process: a body whose RoboGen build is emulated but whose boxes or hinges the emulation
// does not find where the exact layout has them (a mismatch of the two part tables, which the tests rule out
// for every recorded robot). Such a body is built with the exact layout rather than refused.
void noteMismatch(const std::string& why) {
  static std::atomic<bool> said{false};
  if (!said.exchange(true))
    std::cerr << "recolab: part placement \"robogen\": " << why
              << "; this robot is built with the exact layout instead (said once)\n";
}

}  // namespace

RobotModel buildRobotModel(const body::Body& body, PoseSource poses) {
  body::BodyConstraints structural;
  structural.maxSensors = structural.maxMotors = INT_MAX;
  structural.checkOverlap = false;
  if (auto reason = body::checkBody(body, structural)) throw Error("cannot simulate this robot: " + *reason);

  const body::Assembly assembly = body::assemble(body);
  RobotModel model;
  std::optional<FloatPoses> fp;
  if (poses != PoseSource::Assembly && body::robogenBuildEmulated(body)) {
    try {
      fp = floatPoses(body, assembly, poses == PoseSource::RobogenFloatCapped);
    } catch (const Error& e) {
      noteMismatch(e.what());
    }
  }
  model.robogenFloat = fp.has_value();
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
    const auto uself = static_cast<std::size_t>(self);
    if (g.hasJoint) {
      const int child = newBody(id);
      links.push_back(child);
      const Vector3d pivot = fp ? fp->pivot[uself] : part.pose * g.jointPivot;
      const Vector3d axis = fp ? fp->axis[uself] : part.pose.linear() * g.jointAxis;
      const Vector3d hint =
          fp ? Vector3d(fp->link[uself][0].linear().col(0)) : Vector3d(part.pose.linear().col(0));
      if (!finite(pivot) || !finite(axis) || axis.norm() < 1e-9)
        throw Error("cannot simulate this robot: part '" + id + "' has a degenerate hinge");
      joints.push_back({base, child, axisFrame(pivot, axis, hint), body::isMotor(part.node->type),
                        body::isRotationMotor(part.node->type), id});
    }
    for (std::size_t l = 0; l < g.links.size() && l < links.size(); ++l) {
      for (std::size_t k = 0; k < g.links[l].boxes.size(); ++k) {
        const auto& b = g.links[l].boxes[k];
        RobotBox rb;
        if (fp) {
          rb.pose = fp->box[uself][l][k];
        } else {
          rb.pose.linear() = part.pose.linear() * b.axes;
          rb.pose.translation() = part.pose * b.center;
        }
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
    const auto self = static_cast<std::size_t>(part.index);
    const auto& links = linkBody[self];
    // the part frame as each link carries it (the float build moves the links of a part apart slightly)
    auto frame = [&](std::size_t l) { return fp ? fp->link[self][l] : part.pose; };
    for (std::size_t l = 0; l < part.geometry.links.size(); ++l) {
      model.links.push_back(inBody(links[std::min(l, links.size() - 1)], frame(l)));
    }
    if (body::isSensor(part.node->type)) {
      model.sensors.push_back({part.node->type, inBody(links[0], frame(0) * part.geometry.sensorFrame),
                               part.node->id, part.index});
    }
  }
  model.core = inBody(0, Isometry3d::Identity());
  model.hasImu = body.root.type == body::PartType::Core;
  return model;
}

}  // namespace recolab::sim::detail
