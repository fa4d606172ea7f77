// SPDX-License-Identifier: GPL-3.0-or-later
// Model: builds what every Simulation of one robot shares (model_impl.hpp): the robot's physics model, the
// arena's boxes, the start frame, the derived constants and the engine's settings.

#include "recolab/sim/model.hpp"

#include <cmath>
#include <numbers>

#include "bullet_math.hpp"
#include "model_impl.hpp"
#include "recolab/body/parts.hpp"
#include "recolab/common/error.hpp"

namespace recolab::sim {

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Surfaces: Bullet multiplies the two frictions of a contact, so robot parts carry 1 and the arena's
// floor/walls carry arena.friction; the contact then uses exactly the arena's value.
constexpr double kRobotFriction = 1.0;

// The arena's walls and obstacles as boxes.
std::vector<detail::RayBox> arenaBoxes(const arena::Arena& arena) {
  std::vector<detail::RayBox> boxes;
  if (arena.wallHeight > 0) {
    const double h = arena.wallHeight, t = arena.wallThickness;
    const double hx = arena.sizeX / 2, hy = arena.sizeY / 2;
    // Walls stand just outside the arena and overlap at the corners so nothing slips out diagonally.
    const Vector3d xHalf{t / 2, hy + t, h / 2}, yHalf{hx + t, t / 2, h / 2};
    for (double s : {-1.0, 1.0}) {
      const Vector3d xc{s * (hx + t / 2), 0, h / 2}, yc{0, s * (hy + t / 2), h / 2};
      boxes.push_back({xc, Eigen::Matrix3d::Identity(), xHalf});
      boxes.push_back({yc, Eigen::Matrix3d::Identity(), yHalf});
    }
  }
  for (const auto& o : arena.obstacles) {
    const Vector3d half{o.sizeX / 2, o.sizeY / 2, o.sizeZ / 2}, center{o.x, o.y, o.sizeZ / 2};
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(o.yaw, Vector3d::UnitZ()).toRotationMatrix();
    boxes.push_back({center, rot, half});
  }
  return boxes;
}

detail::EngineParams robotEngineParams(const SimConfig& config, const arena::Arena& arena, bool robogen) {
  detail::EngineParams params;
  params.timeStep = static_cast<float>(config.timeStep);
  params.gravity = static_cast<float>(config.gravity);
  params.iterations = config.solverIterations;
  params.jointSweeps = config.jointIterations;
  params.directJoints =
      config.jointSolver == JointSolver::Direct || config.jointSolver == JointSolver::Articulated;
  params.articulatedRows = config.jointSolver == JointSolver::Articulated;
  params.selfCollision = config.selfCollision;
  if (robogen) {
    // RoboGen's contacts (utils/RobogenCollision.cpp) and joint error reduction (dWorldSetERP 0.1).
    params.robogenContacts = true;
    params.freshContacts = config.contactPoints == ContactPoints::Fresh;
    params.erp = detail::robogen::kJointErp;
    params.odeFriction = config.frictionBounds == FrictionBounds::Ode;
    params.schurRows = config.rowCouplings == RowCouplings::Schur;
  }
  params.floorFriction = static_cast<float>(kRobotFriction * arena.friction);
  params.robotFriction = static_cast<float>(kRobotFriction * kRobotFriction);
  return params;
}

detail::BulletParams bulletEngineParams(const SimConfig& config, const arena::Arena& arena, bool robogen) {
  detail::BulletParams params;
  params.timeStep = static_cast<float>(config.timeStep);
  params.gravity = static_cast<float>(config.gravity);
  params.iterations = config.solverIterations;
  params.jointSweeps = config.jointIterations;
  params.arenaFriction = static_cast<float>(arena.friction);
  params.robotFriction = static_cast<float>(kRobotFriction);
  params.selfCollision = config.selfCollision;
  params.robogenContacts = robogen && config.bulletContacts == BulletContacts::Robogen;
  params.dantzig = params.robogenContacts && config.bulletSolver == BulletSolver::Dantzig;
  return params;
}

}  // namespace

Model::Model(const robot::Robot& robot, const arena::Arena& arena, const SimConfig& config,
             const arena::Pose2* start) {
  if (!(config.timeStep > 0) || !(config.actuationHz > 0) || !std::isfinite(config.timeStep))
    throw Error("simulation config: timeStep and actuationHz must be positive");
  if (!(config.solverIterations >= 1)) throw Error("simulation config: solverIterations must be at least 1");
  if (!(config.jointIterations >= 1)) throw Error("simulation config: jointIterations must be at least 1");
  if (!(config.holdSteps >= 0)) throw Error("simulation config: holdSteps must not be negative");
  auto m = std::make_unique<Impl>();
  m->config = config;
  m->arena = arena;
  m->robot = detail::buildRobotModel(robot.body, config.partPlacement == PartPlacement::Robogen
                                                     ? detail::PoseSource::RobogenFloat
                                                 : config.partPlacement == PartPlacement::RobogenCapped
                                                     ? detail::PoseSource::RobogenFloatCapped
                                                     : detail::PoseSource::Assembly);
  m->bodyModel = robot.body.model;
  const bool robogen = robot.body.model == body::BodyModel::Robogen;
  m->robogenSensors = robogen;
  m->dt = config.timeStep;
  m->rangeRad = config.servo.rangeDeg * kDegToRad;
  m->maxImpulse = static_cast<btScalar>(config.servo.maxTorque * config.timeStep);
  m->rotationImpulse = static_cast<btScalar>(body::dims::kRotationMaxTorque * config.timeStep);

  m->start = start ? *start : arena.start();
  m->startFrame = Isometry3d::Identity();
  m->startFrame.translate(Vector3d(m->start.x, m->start.y, config.startHeight - m->robot.minZ));
  m->startFrame.rotate(Eigen::AngleAxisd(m->start.yaw, Vector3d::UnitZ()));

  m->coreInBody = detail::bt(m->robot.core.inBody);
  for (const auto& link : m->robot.links) m->linkInBody.push_back(detail::bt(link.inBody));
  m->imuInputs = m->robot.hasImu ? static_cast<std::size_t>(body::kImuInputs) : 0;
  for (int j : m->robot.motorJoints)
    m->motorRotation.push_back(m->robot.joints[static_cast<std::size_t>(j)].rotation ? 1 : 0);
  m->staticBoxes = arenaBoxes(arena);
  m->robotEngine = robotEngineParams(config, arena, robogen);
  m->bulletEngine = bulletEngineParams(config, arena, robogen);
  impl_ = std::move(m);
}

Model::~Model() = default;

const SimConfig& Model::config() const {
  return impl_->config;
}
const arena::Arena& Model::arena() const {
  return impl_->arena;
}
const arena::Pose2& Model::start() const {
  return impl_->start;
}
body::BodyModel Model::bodyModel() const {
  return impl_->bodyModel;
}
int Model::inputCount() const {
  return static_cast<int>(impl_->inputCount());
}
int Model::motorCount() const {
  return static_cast<int>(impl_->robot.motorJoints.size());
}
int Model::bodyCount() const {
  return static_cast<int>(impl_->robot.bodies.size());
}
int Model::linkCount() const {
  return static_cast<int>(impl_->robot.links.size());
}
double Model::mass() const {
  return impl_->robot.mass;
}

}  // namespace recolab::sim
