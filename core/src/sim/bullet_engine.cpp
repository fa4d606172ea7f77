// SPDX-License-Identifier: GPL-3.0-or-later
#include "bullet_engine.hpp"

#include <BulletCollision/CollisionDispatch/btCompoundCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCompoundCompoundCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>

#include "bullet_math.hpp"
#include "bullet_solver.hpp"
#include "floor_contact.hpp"

namespace recolab::sim::detail {

namespace {

// Collision pools sized for one small robot (Bullet's defaults of 4096 cost megabytes per world).
constexpr int kPoolSize = 256;

// Bullet's filter on the child pairs of two compounds: false for two boxes of one robot part. Shapes carry
// their part in their user index only in a world with RoboGen's self-collision rule (every other shape keeps
// Bullet's -1, and any pair with one passes), so the filter changes nothing in any other world. Bullet's
// filter is a global; it is installed once, before main, so no world ever runs while it is being set.
bool differentParts(const btCollisionShape* a, const btCollisionShape* b) {
  return a->getUserIndex() < 0 || b->getUserIndex() < 0 || a->getUserIndex() != b->getUserIndex();
}

[[maybe_unused]] const bool kSamePartPairsFiltered = [] {
  gCompoundChildShapePairCallback = &differentParts;
  gCompoundCompoundChildShapePairCallback = &differentParts;
  return true;
}();

// The world: Bullet's discrete dynamics world without the parts a single robot with discrete
// collision detection does not use. All bodies, contacts and hinges form one group for the solver (a robot
// is one island; the island manager's union-find and sorting are skipped), AABBs cover the current pose
// only (no continuous-collision swept AABB), and the integrated pose is predicted once per step instead of
// also for the unused interpolation transform and for continuous-collision contacts (no body uses CCD).
class BulletWorld final : public btDiscreteDynamicsWorld {
 public:
  BulletWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
              btCollisionConfiguration* config);

 protected:
  void predictUnconstraintMotion(btScalar timeStep) override;
  void calculateSimulationIslands() override {}
  void createPredictiveContacts(btScalar) override {}
  void solveConstraints(btContactSolverInfo& info) override;

 public:
  /// RoboGen's contacts (ODE's soft ERP and CFM on its contact surface, and ODE's collision tests): before
  /// each solve every contact point gets this error reduction and constraint-force mixing (Bullet's
  /// per-point contact ERP and CFM, in ODE's units) and points that do not penetrate are dropped; after it
  /// every manifold is emptied, so the next step's contacts are found anew, as ODE's are for RoboGen, and
  /// start from zero impulse. Off by default (Bullet's persistent, warm-started manifolds).
  void setRobogenContacts(btScalar erp, btScalar cfm) {
    robogenContacts_ = true;
    contactErp_ = erp;
    contactCfm_ = cfm;
  }

 private:
  bool robogenContacts_ = false;
  btScalar contactErp_ = 0, contactCfm_ = 0;
  btAlignedObjectArray<btCollisionObject*> bodies_;  // scratch, keeps its capacity
};

BulletWorld::BulletWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                         btConstraintSolver* solver, btCollisionConfiguration* config)
    : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config) {
  getDispatchInfo().m_useContinuous = false;
}

void BulletWorld::predictUnconstraintMotion(btScalar timeStep) {
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
    btRigidBody* body = m_nonStaticRigidBodies[i];
    if (!body->isStaticOrKinematicObject()) body->applyDamping(timeStep);
  }
}

void BulletWorld::solveConstraints(btContactSolverInfo& info) {
  bodies_.resize(0);
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) bodies_.push_back(m_nonStaticRigidBodies[i]);
  btTypedConstraint** constraints = m_constraints.size() ? &m_constraints[0] : nullptr;
  const int numManifolds = getDispatcher()->getNumManifolds();
  btPersistentManifold** manifolds = numManifolds ? getDispatcher()->getInternalManifoldPointer() : nullptr;
  if (robogenContacts_) {
    for (int i = 0; i < numManifolds; ++i) {
      btPersistentManifold& m = *manifolds[i];
      for (int k = m.getNumContacts() - 1; k >= 0; --k) {
        btManifoldPoint& p = m.getContactPoint(k);
        if (p.getDistance() > 0) {
          m.removeContactPoint(k);
          continue;
        }
        p.m_contactPointFlags |= BT_CONTACT_FLAG_HAS_CONTACT_ERP | BT_CONTACT_FLAG_HAS_CONTACT_CFM;
        p.m_contactERP = contactErp_;
        p.m_contactCFM = contactCfm_;
      }
    }
  }
  m_constraintSolver->prepareSolve(bodies_.size(), numManifolds);
  if (bodies_.size() > 0)
    m_constraintSolver->solveGroup(&bodies_[0], bodies_.size(), manifolds, numManifolds, constraints,
                                   m_constraints.size(), info, m_debugDrawer, getDispatcher());
  m_constraintSolver->allSolved(info, m_debugDrawer);
  if (robogenContacts_) {
    for (int i = 0; i < numManifolds; ++i) manifolds[i]->clearManifold();
  }
}

template <class Solver>
std::unique_ptr<Solver> makeSolver(const BulletParams& p) {
  auto s = std::make_unique<Solver>();
  s->setJointSweeps(p.jointSweeps);
  if (p.robogenContacts) s->setFrictionSlip(p.slip);
  return s;
}

}  // namespace

struct BulletEngine::Impl {
  const RobotModel& model;
  BulletParams params;
  // Bullet objects, in construction order. ~Impl takes bodies and constraints out of the world first, then
  // members die in reverse order (constraints, bodies, shapes, world, solver, broadphase, dispatcher).
  std::unique_ptr<btDefaultCollisionConfiguration> collisionConfig;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btSimpleBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<BulletWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> bodies;        // robot bodies, model order
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;  // model joint order
  std::vector<btTransform> startTransforms;
  // RoboGen's self-collision rule: bodies hinged together collide too.
  bool hingedCollide = false;

  Impl(const RobotModel& m, const std::vector<RayBox>& staticBoxes, const Eigen::Isometry3d& startFrame,
       const BulletParams& p)
      : model(m), params(p) {
    btDefaultCollisionConstructionInfo cci;
    cci.m_defaultMaxPersistentManifoldPoolSize = kPoolSize;
    cci.m_defaultMaxCollisionAlgorithmPoolSize = kPoolSize;
    collisionConfig = std::make_unique<btDefaultCollisionConfiguration>(cci);
    dispatcher = std::make_unique<btCollisionDispatcher>(collisionConfig.get());
    registerFloorContacts(*dispatcher);
    const int objects = static_cast<int>(model.bodies.size() + staticBoxes.size()) + 8;
    broadphase = std::make_unique<btSimpleBroadphase>(objects);
    if (p.dantzig)
      solver = makeSolver<BulletDantzigSolver>(p);
    else
      solver = makeSolver<BulletSequentialSolver>(p);
    world = std::make_unique<BulletWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                          collisionConfig.get());
    world->setGravity(btVector3(0, 0, -p.gravity));
    world->getSolverInfo().m_numIterations = p.iterations;
    // Two friction directions per contact: with one, a resting robot creeps ~0.1 mm/s on box contacts.
    world->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
    if (p.robogenContacts) {
      // RoboGen's contact model where Bullet's solver takes it (docs/fidelity.md): soft contacts found anew
      // every step, force-dependent slip on the friction rows, no split impulse, the friction pyramid on the
      // contact's fixed tangent basis (btPlaneSpace1, as ODE's dPlaneSpace), joint error reduction, and
      // hinged bodies colliding unless their boxes belong to one part.
      btContactSolverInfo& info = world->getSolverInfo();
      world->setRobogenContacts(p.softErp, p.softCfm);
      info.m_splitImpulse = 0;
      info.m_solverMode |= SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;
      info.m_erp = p.jointErp;
      hingedCollide = p.selfCollision;
    }
    buildArena(staticBoxes);
    buildRobot(startFrame);
  }

  ~Impl() {
    for (auto& h : hinges) world->removeConstraint(h.get());
    for (auto& b : bodies) world->removeRigidBody(b.get());
    for (auto& b : statics) world->removeRigidBody(b.get());
  }

  void addStatic(btCollisionShape* shape, const btTransform& t) {
    btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape);
    info.m_startWorldTransform = t;
    info.m_friction = params.arenaFriction;
    auto b = std::make_unique<btRigidBody>(info);
    world->addRigidBody(b.get(), btBroadphaseProxy::StaticFilter,
                        btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
    statics.push_back(std::move(b));
  }

  // The floor, a static plane at z = 0 that robot bodies meet through FloorCompoundAlgorithm
  // (floor_contact.hpp: each child box's corners below the floor, instead of Bullet's general compound and
  // box-box tests), then the walls and obstacles as static boxes.
  void buildArena(const std::vector<RayBox>& staticBoxes) {
    auto plane = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
    addStatic(plane.get(), btTransform::getIdentity());
    shapes.push_back(std::move(plane));
    for (const RayBox& b : staticBoxes) {
      auto shape = std::make_unique<btBoxShape>(bt(b.halfExtents));
      addStatic(shape.get(), bt(b));
      shapes.push_back(std::move(shape));
    }
  }

  void buildRobot(const Eigen::Isometry3d& startFrame) {
    for (const auto& mb : model.bodies) {
      // No dynamic AABB tree (see the file comment).
      auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(mb.boxes.size()));
      for (const auto& b : mb.boxes) {
        std::unique_ptr<btCollisionShape> child;
        if (b.cylinder)
          child = std::make_unique<btCylinderShapeX>(bt(b.halfExtents));
        else
          child = std::make_unique<btBoxShape>(bt(b.halfExtents));
        // RoboGen's rule: boxes of one part never collide, even across the part's own hinge
        // (differentParts).
        if (hingedCollide) child->setUserIndex(b.part);
        compound->addChildShape(bt(b.pose), child.get());
        shapes.push_back(std::move(child));
      }
      btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mb.mass), nullptr, compound.get(),
                                                    bt(mb.inertia));
      info.m_startWorldTransform = bt(startFrame * mb.pose);
      info.m_friction = params.robotFriction;
      auto body = std::make_unique<btRigidBody>(info);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setUserIndex(static_cast<int>(bodies.size()));
      // Without self-collision the robot's bodies are one filter group that does not collide with itself.
      if (params.selfCollision)
        world->addRigidBody(body.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      else
        world->addRigidBody(body.get(), btBroadphaseProxy::CharacterFilter,
                            btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::CharacterFilter);
      startTransforms.push_back(body->getWorldTransform());
      bodies.push_back(std::move(body));
      shapes.push_back(std::move(compound));
    }
    for (const auto& j : model.joints) {
      auto hinge = std::make_unique<btHingeConstraint>(*bodies[static_cast<std::size_t>(j.bodyA)],
                                                       *bodies[static_cast<std::size_t>(j.bodyB)],
                                                       bt(j.frameA), bt(j.frameB), false);
      world->addConstraint(hinge.get(), /*disableCollisionsBetweenLinkedBodies=*/!hingedCollide);
      hinges.push_back(std::move(hinge));
    }
  }

  // Bodies at rest in their start poses, no contact pairs, no applied impulses.
  void reset() {
    btOverlappingPairCache* pairs = broadphase->getOverlappingPairCache();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      btRigidBody& b = *bodies[i];
      // Drop every contact pair (and its manifold and warm-start impulses) involving this body.
      pairs->removeOverlappingPairsContainingProxy(b.getBroadphaseHandle(), dispatcher.get());
      b.setWorldTransform(startTransforms[i]);
      b.setInterpolationWorldTransform(startTransforms[i]);
      b.setLinearVelocity(btVector3(0, 0, 0));
      b.setAngularVelocity(btVector3(0, 0, 0));
      b.setInterpolationLinearVelocity(btVector3(0, 0, 0));
      b.setInterpolationAngularVelocity(btVector3(0, 0, 0));
      b.clearForces();
      b.updateInertiaTensor();
      b.setHitFraction(1);
      b.setDeactivationTime(0);
      b.forceActivationState(DISABLE_DEACTIVATION);
      world->updateSingleAabb(&b);
    }
    for (auto& h : hinges) {
      h->internalSetAppliedImpulse(0);
      h->enableAngularMotor(false, 0, 0);
    }
    solver->reset();
    solver->setRandSeed(0);
  }
};

BulletEngine::BulletEngine(const RobotModel& model, const std::vector<RayBox>& statics,
                           const Eigen::Isometry3d& startFrame, const BulletParams& params)
    : impl_(std::make_unique<Impl>(model, statics, startFrame, params)) {}
BulletEngine::~BulletEngine() = default;

void BulletEngine::reset() {
  impl_->reset();
}
void BulletEngine::step() {
  const btScalar dt = impl_->params.timeStep;
  impl_->world->stepSimulation(dt, 0, dt);
}
void BulletEngine::setMotor(int j, bool on, float velocity, float maxImpulse) {
  impl_->hinges[static_cast<std::size_t>(j)]->enableAngularMotor(on, velocity, maxImpulse);
}
int BulletEngine::bodyCount() const {
  return static_cast<int>(impl_->bodies.size());
}
const btTransform& BulletEngine::pose(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)]->getWorldTransform();
}
const btVector3& BulletEngine::linearVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)]->getLinearVelocity();
}
const btVector3& BulletEngine::angularVelocity(int body) const {
  return impl_->bodies[static_cast<std::size_t>(body)]->getAngularVelocity();
}
float BulletEngine::hingeAngle(int j) const {
  return impl_->hinges[static_cast<std::size_t>(j)]->getHingeAngle();
}
void BulletEngine::hingePivots(int j, btVector3& onA, btVector3& onB) const {
  const btHingeConstraint& h = *impl_->hinges[static_cast<std::size_t>(j)];
  onA = h.getRigidBodyA().getWorldTransform() * h.getAFrame().getOrigin();
  onB = h.getRigidBodyB().getWorldTransform() * h.getBFrame().getOrigin();
}
int BulletEngine::contactCount() const {
  int n = 0;
  btDispatcher& d = *impl_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) n += d.getManifoldByIndexInternal(i)->getNumContacts();
  return n;
}

}  // namespace recolab::sim::detail
