// SPDX-License-Identifier: GPL-3.0-or-later
// Experiment (rigid bodies or btMultiBody links, chosen by measurement): the same robots built
// as one btMultiBody (Featherstone, reduced coordinates: hinges are exact, not constraint rows) and timed
// against the product's simulator (rigid bodies + btHingeConstraints, recolab::sim::Simulation), both driven
// open-loop by the same servo targets. Not part of the product; results are in docs/performance-sim.md.
//
//   multibody-probe [--parts N ...] [--robot ROBOT.json ...] [--seconds S] [--reps R]
//
// Both worlds: the same collision shapes (one compound of boxes per rigid group), the same floor box and
// friction, 10 solver iterations, two friction directions, RoboGen's servo model. The product's figure
// includes its sensors and divergence check (about 1.5 % of a step); the probe's multibody world has none.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bench_reference.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "sim/robot_model.hpp"

namespace {

using namespace recolab;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDriveHz = 1.0;  // open-loop servo drive: sin(2π f t + motor index)

btVector3 bt(const Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}
btMatrix3x3 bt(const Matrix3d& r) {
  return btMatrix3x3(
      static_cast<btScalar>(r(0, 0)), static_cast<btScalar>(r(0, 1)), static_cast<btScalar>(r(0, 2)),
      static_cast<btScalar>(r(1, 0)), static_cast<btScalar>(r(1, 1)), static_cast<btScalar>(r(1, 2)),
      static_cast<btScalar>(r(2, 0)), static_cast<btScalar>(r(2, 1)), static_cast<btScalar>(r(2, 2)));
}
btTransform bt(const Isometry3d& t) {
  return btTransform(bt(Matrix3d(t.linear())), bt(Vector3d(t.translation())));
}
btQuaternion quat(const Matrix3d& r) {
  btQuaternion q;
  bt(r).getRotation(q);
  return q;
}

// Network-style outputs in [0, 1] of control step k (the servo targets), the same for both worlds.
void driveTargets(int k, double controlDt, std::vector<double>& outputs) {
  for (std::size_t m = 0; m < outputs.size(); ++m)
    outputs[m] =
        0.5 + 0.5 * std::sin(2 * std::numbers::pi * kDriveHz * k * controlDt + static_cast<double>(m));
}

struct Timing {
  double stepsPerSecond = 0;
  double travelled = 0;  // m, core's horizontal displacement
  bool ok = true;
  std::string note;
};

Timing timeRigid(const robot::Robot& r, const arena::Arena& arena, const sim::SimConfig& cfg, int steps) {
  sim::Simulation s(r, arena, cfg);
  std::vector<double> outputs(static_cast<std::size_t>(s.motorCount()));
  const int perControl = cfg.stepsPerControl();
  const sim::CorePose start = s.corePose();
  const double t0 = cli::threadCpuSeconds();
  int done = 0;
  for (int k = 0; done < steps; ++k) {
    driveTargets(k, perControl * cfg.timeStep, outputs);
    s.setMotorTargets(outputs);
    for (int i = 0; i < perControl && done < steps; ++i, ++done) {
      if (!s.stepPhysics()) return {0, 0, false, s.invalidReason()};
    }
  }
  const double t = cli::threadCpuSeconds() - t0;
  const sim::CorePose end = s.corePose();
  return {steps / t, std::hypot(end.x - start.x, end.y - start.y), true, ""};
}

// The multibody world. Owns everything Bullet needs, destroyed in reverse order.
struct MultiBodyWorld {
  btDefaultCollisionConfiguration collision;
  btCollisionDispatcher dispatcher{&collision};
  btSimpleBroadphase broadphase{64};
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision};
  std::deque<std::unique_ptr<btCollisionShape>> shapes;
  std::deque<std::unique_ptr<btCollisionObject>> objects;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;
  std::vector<int> motorLinks;  // per motor output
  std::unique_ptr<btRigidBody> floor;
  double buildError = 0;  // m, largest distance between a link's Featherstone pose and the assembled one

  ~MultiBodyWorld() {
    for (auto& m : motors) world.removeMultiBodyConstraint(m.get());
    if (body) world.removeMultiBody(body.get());
    for (auto& o : objects) world.removeCollisionObject(o.get());
    if (floor) world.removeRigidBody(floor.get());
  }
};

std::unique_ptr<MultiBodyWorld> buildMultiBody(const robot::Robot& r, const arena::Arena& arena,
                                               const sim::SimConfig& cfg) {
  auto w = std::make_unique<MultiBodyWorld>();
  w->world.setGravity(btVector3(0, 0, static_cast<btScalar>(-cfg.gravity)));
  w->world.getSolverInfo().m_numIterations = cfg.solverIterations;
  w->world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

  // Floor: the product's thick static box.
  auto floorShape = std::make_unique<btBoxShape>(btVector3(
      static_cast<btScalar>(arena.sizeX / 2 + 1.0), static_cast<btScalar>(arena.sizeY / 2 + 1.0), 0.5f));
  btRigidBody::btRigidBodyConstructionInfo fi(0, nullptr, floorShape.get());
  fi.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.5f));
  fi.m_friction = static_cast<btScalar>(arena.friction);
  w->floor = std::make_unique<btRigidBody>(fi);
  w->world.addRigidBody(w->floor.get(), btBroadphaseProxy::StaticFilter,
                        btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  w->shapes.push_back(std::move(floorShape));

  const sim::detail::RobotModel model =
      sim::detail::buildRobotModel(r.body, sim::detail::PoseSource::RobogenFloat);
  const arena::Pose2 pose = arena.start();
  Isometry3d start = Isometry3d::Identity();
  start.translate(Vector3d(pose.x, pose.y, -model.minZ));
  start.rotate(Eigen::AngleAxisd(pose.yaw, Vector3d::UnitZ()));

  // Links in breadth-first order from the core's body, so every parent precedes its children.
  const int bodies = static_cast<int>(model.bodies.size());
  std::vector<int> linkOf(static_cast<std::size_t>(bodies), -2), jointOfLink;
  linkOf[0] = -1;  // the base
  std::vector<int> order{0};
  for (std::size_t q = 0; q < order.size(); ++q) {
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const auto& jt = model.joints[j];
      if (jt.bodyA != order[q] || linkOf[static_cast<std::size_t>(jt.bodyB)] != -2) continue;
      linkOf[static_cast<std::size_t>(jt.bodyB)] = static_cast<int>(jointOfLink.size());
      jointOfLink.push_back(static_cast<int>(j));
      order.push_back(jt.bodyB);
    }
  }
  if (static_cast<int>(order.size()) != bodies)
    throw std::runtime_error("robot model is not a tree from the core");

  const auto& base = model.bodies[0];
  w->body = std::make_unique<btMultiBody>(static_cast<int>(jointOfLink.size()),
                                          static_cast<btScalar>(base.mass), bt(base.inertia), false, false);
  btMultiBody& mb = *w->body;
  const Isometry3d baseWorld = start * base.pose;
  mb.setBasePos(bt(Vector3d(baseWorld.translation())));
  mb.setWorldToBaseRot(quat(baseWorld.linear().transpose()));
  for (std::size_t l = 0; l < jointOfLink.size(); ++l) {
    const auto& jt = model.joints[static_cast<std::size_t>(jointOfLink[l])];
    const auto& a = model.bodies[static_cast<std::size_t>(jt.bodyA)];
    const auto& b = model.bodies[static_cast<std::size_t>(jt.bodyB)];
    const Matrix3d rA = a.pose.linear(), rB = b.pose.linear();
    mb.setupRevolute(static_cast<int>(l), static_cast<btScalar>(b.mass), bt(b.inertia),
                     linkOf[static_cast<std::size_t>(jt.bodyA)], quat(rB.transpose() * rA),
                     bt(Vector3d(jt.frameB.linear().col(2))), bt(Vector3d(jt.frameA.translation())),
                     bt(Vector3d(-jt.frameB.translation())), true);
  }
  mb.finalizeMultiDof();
  mb.setLinearDamping(0);
  mb.setAngularDamping(0);
  mb.setHasSelfCollision(true);
  mb.setCanSleep(false);
  w->world.addMultiBody(&mb);

  auto collider = [&](int link, const sim::detail::ModelBody& mbody) {
    auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(mbody.boxes.size()));
    for (const auto& box : mbody.boxes) {
      auto s = std::make_unique<btBoxShape>(bt(box.halfExtents));
      compound->addChildShape(bt(box.pose), s.get());
      w->shapes.push_back(std::move(s));
    }
    auto c = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
    c->setCollisionShape(compound.get());
    c->setFriction(1.0f);
    c->setWorldTransform(bt(start * mbody.pose));
    w->world.addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (link < 0)
      mb.setBaseCollider(c.get());
    else
      mb.getLink(link).m_collider = c.get();
    w->shapes.push_back(std::move(compound));
    w->objects.push_back(std::move(c));
  };
  collider(-1, base);
  for (std::size_t l = 0; l < jointOfLink.size(); ++l)
    collider(static_cast<int>(l), model.bodies[static_cast<std::size_t>(order[l + 1])]);

  // Check the Featherstone build against the assembled robot: every link where the rigid world puts it.
  btAlignedObjectArray<btQuaternion> w2l;
  btAlignedObjectArray<btVector3> origins;
  mb.updateCollisionObjectWorldTransforms(w2l, origins);
  for (std::size_t l = 0; l < jointOfLink.size(); ++l) {
    const Isometry3d want = start * model.bodies[static_cast<std::size_t>(order[l + 1])].pose;
    const btTransform got = mb.getLink(static_cast<int>(l)).m_collider->getWorldTransform();
    w->buildError = std::max(
        w->buildError, static_cast<double>((got.getOrigin() - bt(Vector3d(want.translation()))).length()));
    const btMatrix3x3 dr = got.getBasis() * bt(Matrix3d(want.linear())).transpose();
    w->buildError =
        std::max(w->buildError, static_cast<double>(std::abs(3.0f - (dr[0][0] + dr[1][1] + dr[2][2]))));
  }

  const btScalar maxImpulse = static_cast<btScalar>(cfg.servo.maxTorque * cfg.timeStep);
  for (int j : model.motorJoints) {
    const int link =
        static_cast<int>(std::find(jointOfLink.begin(), jointOfLink.end(), j) - jointOfLink.begin());
    auto m = std::make_unique<btMultiBodyJointMotor>(&mb, link, 0, maxImpulse);
    w->world.addMultiBodyConstraint(m.get());
    w->motors.push_back(std::move(m));
    w->motorLinks.push_back(link);
  }
  return w;
}

Timing timeMultiBody(const robot::Robot& r, const arena::Arena& arena, const sim::SimConfig& cfg, int steps,
                     double& buildError) {
  auto w = buildMultiBody(r, arena, cfg);
  buildError = w->buildError;
  btMultiBody& mb = *w->body;
  const int perControl = cfg.stepsPerControl();
  const double range = cfg.servo.rangeDeg * std::numbers::pi / 180.0;
  std::vector<double> outputs(w->motors.size()), targets(w->motors.size());
  const btVector3 start = mb.getBasePos();
  const auto dt = static_cast<btScalar>(cfg.timeStep);
  const double t0 = cli::threadCpuSeconds();
  int done = 0;
  for (int k = 0; done < steps; ++k) {
    driveTargets(k, perControl * cfg.timeStep, outputs);
    for (std::size_t m = 0; m < outputs.size(); ++m) targets[m] = (outputs[m] * 2.0 - 1.0) * range;
    for (int i = 0; i < perControl && done < steps; ++i, ++done) {
      for (std::size_t m = 0; m < w->motors.size(); ++m) {
        const double angle = mb.getJointPos(w->motorLinks[m]);
        const double v = std::clamp(-cfg.servo.proportionalGain * (angle - targets[m]) / cfg.timeStep,
                                    -cfg.servo.maxVelocity, cfg.servo.maxVelocity);
        w->motors[m]->setVelocityTarget(static_cast<btScalar>(v));
      }
      w->world.stepSimulation(dt, 0, dt);
      const btVector3 p = mb.getBasePos();
      if (!std::isfinite(p.x()) || mb.getBaseVel().length() > cfg.maxLinearVelocity)
        return {0, 0, false, "diverged at step " + std::to_string(done)};
    }
  }
  const double t = cli::threadCpuSeconds() - t0;
  const btVector3 end = mb.getBasePos();
  return {steps / t, std::hypot(end.x() - start.x(), end.y() - start.y()), true, ""};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> parts;
  std::vector<std::string> files;
  double seconds = 20;
  int reps = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--parts" && i + 1 < argc)
      parts.push_back(std::atoi(argv[++i]));
    else if (a == "--robot" && i + 1 < argc)
      files.push_back(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else if (a == "--reps" && i + 1 < argc)
      reps = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: multibody-probe [--parts N ...] [--robot FILE ...] [--seconds S] [--reps R]\n");
      return 2;
    }
  }
  if (parts.empty() && files.empty()) parts = {5, 10, 15};
  std::vector<std::pair<std::string, robot::Robot>> robots;
  for (int p : parts) robots.emplace_back(std::to_string(p) + " parts", cli::learningReferenceRobot(p));
  for (const auto& f : files) robots.emplace_back(f, robot::loadRobot(f));
  const arena::Arena arena = arena::loadArena(resolveData("open", "arenas", ".json"));
  sim::SimConfig cfg;
  const int steps = static_cast<int>(seconds / cfg.timeStep);
  std::printf(
      "multibody-probe: %g simulated s per run, best of %d, one thread, CPU time, arena open, open-loop "
      "drive\n\n",
      seconds, reps);
  std::printf("%-22s %7s %7s %14s %14s %8s %11s %11s %10s\n", "robot", "bodies", "motors", "rigid steps/s",
              "multibody st/s", "ratio", "rigid m", "multibody m", "build err");
  for (const auto& [label, r] : robots) {
    const auto model = sim::detail::buildRobotModel(r.body, sim::detail::PoseSource::RobogenFloat);
    Timing best{}, bestMb{};
    double buildError = 0;
    for (int k = 0; k < reps; ++k) {
      const Timing t = timeRigid(r, arena, cfg, steps);
      const Timing m = timeMultiBody(r, arena, cfg, steps, buildError);
      if (!t.ok || !m.ok) {
        std::printf("%-22s rigid: %s; multibody: %s\n", label.c_str(), t.ok ? "ok" : t.note.c_str(),
                    m.ok ? "ok" : m.note.c_str());
        best.ok = bestMb.ok = false;
        break;
      }
      if (t.stepsPerSecond > best.stepsPerSecond) best = t;
      if (m.stepsPerSecond > bestMb.stepsPerSecond) bestMb = m;
    }
    if (!best.ok || !bestMb.ok) continue;
    std::printf("%-22s %7zu %7zu %14.0f %14.0f %7.2fx %11.4f %11.4f %10.1e\n", label.c_str(),
                model.bodies.size(), model.motorJoints.size(), best.stepsPerSecond, bestMb.stepsPerSecond,
                bestMb.stepsPerSecond / best.stepsPerSecond, best.travelled, bestMb.travelled, buildError);
  }
  return 0;
}
