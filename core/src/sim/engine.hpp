// SPDX-License-Identifier: GPL-3.0-or-later
// Engine: the one interface Simulation drives its physics through, whichever engine SimConfig::engine
// names: ReCoLab's RobotEngine (robot_engine.hpp) or the Bullet world (bullet_engine.hpp). Both have the
// same members (the PhysicsEngine concept checks it); Engine forwards each call to the one it holds with a
// branch, not a virtual call, since the state is read per body and per step.
//
// Internal to the simulator: Bullet's LinearMath types are used for the geometry; none leaves core/src/sim.

#pragma once

#include <LinearMath/btTransform.h>

#include <concepts>
#include <memory>
#include <utility>

#include "bullet_engine.hpp"
#include "robot_engine.hpp"

namespace recolab::sim::detail {

/// What Simulation needs of a physics engine; both engines' headers declare these members, documented here:
/// - `reset()`: back to the start, every body at its start pose and at rest, no contacts, no motors;
/// - `step()`: one time step;
/// - `setMotor(j, on, velocity, maxImpulse)`: the servo of joint `j`, a target velocity (rad/s) and the
///   largest impulse per step (N·m·s); `on` false removes it;
/// - `bodyCount()`, `pose(body)` (the body frame: centre of mass and principal axes, in the world),
///   `linearVelocity(body)`, `angularVelocity(body)`;
/// - `hingeAngle(j)`: joint `j`'s angle, rad, in Bullet's convention (B's y axis measured in A's x-y plane);
/// - `hingePivots(j, onA, onB)`: the hinge's pivot as seen from each side, in the world (equal when the
///   joint holds exactly);
/// - `contactCount()`: contact points in use after the last step (for tests and profiles).
template <class E>
concept PhysicsEngine = requires(E& e, const E& c, int i, bool on, float f, btVector3& v) {
  e.reset();
  e.step();
  e.setMotor(i, on, f, f);
  { c.bodyCount() } -> std::same_as<int>;
  { c.pose(i) } -> std::same_as<const btTransform&>;
  { c.linearVelocity(i) } -> std::same_as<const btVector3&>;
  { c.angularVelocity(i) } -> std::same_as<const btVector3&>;
  { c.hingeAngle(i) } -> std::same_as<float>;
  c.hingePivots(i, v, v);
  { c.contactCount() } -> std::same_as<int>;
};
static_assert(PhysicsEngine<RobotEngine>);
static_assert(PhysicsEngine<BulletEngine>);

class Engine {
  // The engine held, as its own type.
  template <class F>
  decltype(auto) visit(F&& f) {
    return robot_ ? f(*robot_) : f(*bullet_);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return robot_ ? f(std::as_const(*robot_)) : f(std::as_const(*bullet_));
  }

 public:
  Engine() = default;
  explicit Engine(std::unique_ptr<RobotEngine> e) : robot_(std::move(e)) {}
  explicit Engine(std::unique_ptr<BulletEngine> e) : bullet_(std::move(e)) {}

  void reset() {
    visit([](auto& e) { e.reset(); });
  }
  void step() {
    visit([](auto& e) { e.step(); });
  }
  void setMotor(int j, bool on, float velocity, float maxImpulse) {
    visit([&](auto& e) { e.setMotor(j, on, velocity, maxImpulse); });
  }
  int bodyCount() const {
    return visit([](const auto& e) { return e.bodyCount(); });
  }
  const btTransform& pose(int body) const {
    return visit([body](const auto& e) -> const btTransform& { return e.pose(body); });
  }
  const btVector3& linearVelocity(int body) const {
    return visit([body](const auto& e) -> const btVector3& { return e.linearVelocity(body); });
  }
  const btVector3& angularVelocity(int body) const {
    return visit([body](const auto& e) -> const btVector3& { return e.angularVelocity(body); });
  }
  float hingeAngle(int j) const {
    return visit([j](const auto& e) { return e.hingeAngle(j); });
  }
  void hingePivots(int j, btVector3& onA, btVector3& onB) const {
    visit([&](const auto& e) { e.hingePivots(j, onA, onB); });
  }
  int contactCount() const {
    return visit([](const auto& e) { return e.contactCount(); });
  }

 private:
  std::unique_ptr<RobotEngine> robot_;
  std::unique_ptr<BulletEngine> bullet_;
};

}  // namespace recolab::sim::detail
