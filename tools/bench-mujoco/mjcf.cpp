// SPDX-License-Identifier: GPL-3.0-or-later
// The MJCF generator (mjcf.hpp).

#include "mjcf.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

#include "recolab/common/error.hpp"

namespace recolab::bench {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// Arena geoms: contype 2, conaffinity 1. Robot geoms: contype 1 and conaffinity 3 (the arena and each
// other) with self-collision, else conaffinity 2 (the arena only).
constexpr const char* kRobotMasks = R"( contype="1" conaffinity="3")";
constexpr const char* kRobotAloneMasks = R"( contype="1" conaffinity="2")";
constexpr const char* kArenaMasks = R"( contype="2" conaffinity="1")";

// Whether box `a` (on the hinge's parent body) and box `b` (on its child body) can touch at some hinge
// angle: b's bounding sphere turns about the axis through `pivot` along unit `axis`, staying at its axial
// height and distance from the axis; the closest it comes to a's sphere centre is the distance in that
// (height, distance) plane.
bool canMeet(const Vector3d& ca, double ra, const Vector3d& cb, double rb, const Vector3d& pivot,
             const Vector3d& axis) {
  const Vector3d da = ca - pivot, db = cb - pivot;
  const double ha = da.dot(axis), hb = db.dot(axis);
  const double pa = (da - ha * axis).norm(), pb = (db - hb * axis).norm();
  return std::hypot(ha - hb, pa - pb) <= ra + rb;
}

struct Writer {
  std::ostringstream out;
  Writer() { out << std::setprecision(std::numeric_limits<double>::max_digits10); }
  void vec(const Vector3d& v) { out << v.x() << ' ' << v.y() << ' ' << v.z(); }
  void quat(const Matrix3d& r) {
    Quaterniond q(r);
    q.normalize();
    out << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  }
  void pose(const Isometry3d& t) {
    out << " pos=\"";
    vec(t.translation());
    out << "\" quat=\"";
    quat(t.linear());
    out << '"';
  }
};

struct Builder {
  Builder(const sim::detail::RobotModel& m, const arena::Arena& a, const sim::SimConfig& c,
          const MjcfOptions& o)
      : model(m), arena(a), config(c), options(o) {}
  const sim::detail::RobotModel& model;
  const arena::Arena& arena;
  const sim::SimConfig& config;
  const MjcfOptions& options;
  Mjcf result;
  Writer w;
  std::vector<std::vector<int>> children;   // body -> joints whose child side it is the parent of
  std::vector<int> parentJoint;             // body -> the joint it hangs from (-1: the core's body)
  std::vector<int> motorOf;                 // joint -> motor index (-1: passive)
  std::vector<std::vector<int>> bodyGeoms;  // body -> robot geom indices

  void body(int b, const Isometry3d& parentPose, int depth) {
    const auto& mb = model.bodies[static_cast<std::size_t>(b)];
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    w.out << indent << "<body name=\"b" << b << "\"";
    w.pose(parentPose.inverse() * mb.pose);
    w.out << ">\n";
    w.out << indent << "  <inertial pos=\"0 0 0\" mass=\"" << mb.mass << "\" diaginertia=\"";
    w.vec(mb.inertia);
    w.out << "\"/>\n";
    result.mass += mb.mass;
    if (b == 0) {
      w.out << indent << "  <freejoint name=\"root\"/>\n";
    } else {
      const int j = parentJoint[static_cast<std::size_t>(b)];
      const auto& mj = model.joints[static_cast<std::size_t>(j)];
      w.out << indent << "  <joint name=\"j" << j << "\" type=\"hinge\" pos=\"";
      w.vec(mj.frameB.translation());
      w.out << "\" axis=\"";
      w.vec(-mj.frameB.linear().col(2));
      // Armature only on servos (their rotor); a passive hinge swings freely as in ReCoLab.
      w.out << "\" armature=\"" << (mj.active ? options.armature : 0.0)
            << "\" damping=\"0\" limited=\"false\"/>\n";
    }
    for (const auto& box : mb.boxes) {
      const int g = static_cast<int>(result.geomPart.size());
      result.geomPart.push_back(box.part);
      bodyGeoms[static_cast<std::size_t>(b)].push_back(g);
      if (box.cylinder) {
        // MuJoCo's cylinders lie along their z, the simulator's along the box's x.
        w.out << indent << "  <geom name=\"g" << g << "\" type=\"cylinder\" size=\"" << box.halfExtents.y()
              << ' ' << box.halfExtents.x() << '"';
        w.pose(box.pose * Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitY()));
      } else {
        w.out << indent << "  <geom name=\"g" << g << "\" type=\"box\" size=\"";
        w.vec(box.halfExtents);
        w.out << '"';
        w.pose(box.pose);
      }
      w.out << (config.selfCollision ? kRobotMasks : kRobotAloneMasks) << " friction=\"" << arena.friction
            << " 0.005 0.0001\"/>\n";
    }
    if (b == model.core.body) {
      w.out << indent << "  <site name=\"core\"";
      w.pose(model.core.inBody);
      w.out << "/>\n";
    }
    for (std::size_t s = 0; s < model.sensors.size(); ++s) {
      if (model.sensors[s].frame.body != b) continue;
      w.out << indent << "  <site name=\"sensor" << s << "\"";
      w.pose(model.sensors[s].frame.inBody);
      w.out << "/>\n";
    }
    for (int j : children[static_cast<std::size_t>(b)])
      body(model.joints[static_cast<std::size_t>(j)].bodyB, mb.pose, depth + 1);
    w.out << indent << "</body>\n";
  }

  void staticBox(const std::string& name, const Vector3d& center, const Matrix3d& rot, const Vector3d& half) {
    w.out << "    <geom name=\"" << name << "\" type=\"box\" size=\"";
    w.vec(half);
    w.out << '"';
    Isometry3d t = Isometry3d::Identity();
    t.linear() = rot;
    t.translation() = center;
    w.pose(t);
    w.out << kArenaMasks << " friction=\"" << arena.friction << " 0.005 0.0001\"/>\n";
  }

  void run(const Isometry3d& start) {
    const std::size_t nb = model.bodies.size();
    children.assign(nb, {});
    parentJoint.assign(nb, -1);
    bodyGeoms.assign(nb, {});
    motorOf.assign(model.joints.size(), -1);
    for (std::size_t m = 0; m < model.motorJoints.size(); ++m)
      motorOf[static_cast<std::size_t>(model.motorJoints[m])] = static_cast<int>(m);
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const auto& mj = model.joints[j];
      if (mj.bodyB <= 0 || static_cast<std::size_t>(mj.bodyB) >= nb ||
          parentJoint[static_cast<std::size_t>(mj.bodyB)] >= 0)
        throw Error("MJCF: hinge '" + mj.partId + "' does not form a tree of bodies");
      parentJoint[static_cast<std::size_t>(mj.bodyB)] = static_cast<int>(j);
      children[static_cast<std::size_t>(mj.bodyA)].push_back(static_cast<int>(j));
    }
    if (!options.kv.empty() && options.kv.size() != model.motorJoints.size())
      throw Error("MJCF: " + std::to_string(options.kv.size()) + " actuator gains for " +
                  std::to_string(model.motorJoints.size()) + " motors");

    w.out << "<mujoco model=\"recolab\">\n";
    w.out << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
    w.out << "  <option timestep=\"" << config.timeStep << "\" gravity=\"0 0 " << -config.gravity
          << "\" integrator=\"" << options.integrator
          << "\" solver=\"Newton\" cone=\"pyramidal\" iterations=\"" << options.iterations
          << "\" tolerance=\"" << options.tolerance << "\"/>\n";
    w.out << "  <size nconmax=\"" << options.nconmax << "\" njmax=\"" << options.njmax << "\"/>\n";
    w.out << "  <default>\n    <geom condim=\"3\" solref=\"" << options.solrefTime << ' '
          << options.solrefDamping << "\" solimp=\"" << options.solimp[0] << ' ' << options.solimp[1] << ' '
          << options.solimp[2] << "\"/>\n  </default>\n";
    w.out << "  <worldbody>\n";
    w.out << "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\"" << kArenaMasks << " friction=\""
          << arena.friction << " 0.005 0.0001\"/>\n";
    // Walls and obstacles as sim::Simulation builds them (simulation.cpp, buildArena).
    int wall = 0;
    if (arena.wallHeight > 0) {
      const double h = arena.wallHeight, t = arena.wallThickness;
      const double hx = arena.sizeX / 2, hy = arena.sizeY / 2;
      const Vector3d xHalf{t / 2, hy + t, h / 2}, yHalf{hx + t, t / 2, h / 2};
      for (double s : {-1.0, 1.0}) {
        staticBox("wall" + std::to_string(wall++), {s * (hx + t / 2), 0, h / 2}, Matrix3d::Identity(), xHalf);
        staticBox("wall" + std::to_string(wall++), {0, s * (hy + t / 2), h / 2}, Matrix3d::Identity(), yHalf);
      }
    }
    int obstacle = 0;
    for (const auto& o : arena.obstacles) {
      staticBox("obstacle" + std::to_string(obstacle++), {o.x, o.y, o.sizeZ / 2},
                Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix(),
                {o.sizeX / 2, o.sizeY / 2, o.sizeZ / 2});
    }
    if (nb > 0) body(0, start.inverse(), 2);
    w.out << "  </worldbody>\n";

    // A hinge's two bodies: MuJoCo's filter never lets a parent meet its child, so their boxes of different
    // parts that can meet are explicit pairs.
    if (config.selfCollision && options.hingePairs) {
      std::ostringstream pairs;
      pairs << std::setprecision(std::numeric_limits<double>::max_digits10);
      for (const auto& mj : model.joints) {
        const auto& a = model.bodies[static_cast<std::size_t>(mj.bodyA)];
        const auto& b = model.bodies[static_cast<std::size_t>(mj.bodyB)];
        // The hinge in the robot frame (both joint frames coincide there).
        const Isometry3d hinge = a.pose * mj.frameA;
        const Vector3d pivot = hinge.translation(), axis = hinge.linear().col(2);
        const auto& ga = bodyGeoms[static_cast<std::size_t>(mj.bodyA)];
        const auto& gb = bodyGeoms[static_cast<std::size_t>(mj.bodyB)];
        for (std::size_t i = 0; i < a.boxes.size(); ++i) {
          for (std::size_t k = 0; k < b.boxes.size(); ++k) {
            if (a.boxes[i].part == b.boxes[k].part) continue;
            if (!canMeet(a.pose * a.boxes[i].pose.translation(), a.boxes[i].halfExtents.norm(),
                         b.pose * b.boxes[k].pose.translation(), b.boxes[k].halfExtents.norm(), pivot, axis))
              continue;
            pairs << "    <pair geom1=\"g" << ga[i] << "\" geom2=\"g" << gb[k]
                  << "\" condim=\"3\" friction=\"1 1 0.005 0.0001 0.0001\"/>\n";
            ++result.pairs;
          }
        }
      }
      if (result.pairs > 0) w.out << "  <contact>\n" << pairs.str() << "  </contact>\n";
    }

    if (!model.motorJoints.empty()) {
      w.out << "  <actuator>\n";
      for (std::size_t m = 0; m < model.motorJoints.size(); ++m) {
        const double kv = options.kv.empty() ? 1e-3 : options.kv[m];
        w.out << "    <velocity name=\"servo" << m << "\" joint=\"j" << model.motorJoints[m] << "\" kv=\""
              << kv << "\" forcelimited=\"true\" forcerange=\"" << -config.servo.maxTorque << ' '
              << config.servo.maxTorque << "\" ctrllimited=\"false\"/>\n";
      }
      w.out << "  </actuator>\n";
    }
    w.out << "</mujoco>\n";
    result.bodies = static_cast<int>(nb);
    result.joints = static_cast<int>(model.joints.size());
    result.xml = w.out.str();
  }
};

}  // namespace

Eigen::Isometry3d startFrame(const sim::detail::RobotModel& model, const arena::Arena& arena,
                             const sim::SimConfig& config) {
  const arena::Pose2 pose = arena.start();
  Isometry3d f = Isometry3d::Identity();
  f.translate(Vector3d(pose.x, pose.y, config.startHeight - model.minZ));
  f.rotate(Eigen::AngleAxisd(pose.yaw, Vector3d::UnitZ()));
  return f;
}

Mjcf writeMjcf(const sim::detail::RobotModel& model, const Eigen::Isometry3d& start,
               const arena::Arena& arena, const sim::SimConfig& config, const MjcfOptions& options) {
  Builder b(model, arena, config, options);
  b.run(start);
  return std::move(b.result);
}

}  // namespace recolab::bench
