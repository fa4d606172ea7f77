// SPDX-License-Identifier: GPL-3.0-or-later
// Simulation settings: derived step counts and the JSON form (every field optional, defaults are RoboGen's).

#include "recolab/sim/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace recolab::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A strictly positive, finite field (a time step or a limit of 0 would make the simulation meaningless).
double positive(const JsonCursor& c, std::string_view key, double fallback) {
  auto f = c.optional(key);
  if (!f) return fallback;
  const double v = f->getDouble();
  if (!(v > 0.0) || !std::isfinite(v)) f->fail("must be a positive number, got " + f->value().dump());
  return v;
}
// A field naming one of `values` (`name` gives each its JSON word).
template <typename E>
E choice(const JsonCursor& c, std::string_view key, E fallback, std::initializer_list<E> values,
         std::string_view (*name)(E)) {
  auto f = c.optional(key);
  if (!f) return fallback;
  const std::string word = f->getString();
  std::string known;
  std::size_t i = 0;
  for (E v : values) {
    if (word == name(v)) return v;
    known += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + ("\"" + std::string(name(v)) + "\"");
    ++i;
  }
  f->fail("must be " + known + ", got \"" + word + "\"");
  return fallback;
}
}  // namespace

namespace {
std::string num(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}
}  // namespace

std::optional<std::pair<std::string, std::string>> timeProblem(const SimConfig& c) {
  if (!(c.timeStep >= kMinTimeStep && c.timeStep <= kMaxTimeStep))
    return std::pair{std::string("timeStep"), "must be in [" + num(kMinTimeStep) + ", " + num(kMaxTimeStep) +
                                                  "] s, got " + num(c.timeStep)};
  if (!(c.actuationHz >= kMinActuationHz && c.actuationHz <= kMaxActuationHz))
    return std::pair{std::string("actuationHz"), "must be in [" + num(kMinActuationHz) + ", " +
                                                     num(kMaxActuationHz) + "] Hz, got " +
                                                     num(c.actuationHz)};
  if (!(c.seconds > 0.0 && c.seconds <= kMaxSeconds))
    return std::pair{std::string("seconds"),
                     "must be in (0, " + num(kMaxSeconds) + "] s, got " + num(c.seconds)};
  if (c.controlSteps() < 1)
    return std::pair{std::string("seconds"), num(c.seconds) + " s is shorter than one control period (" +
                                                 num(c.controlPeriod()) +
                                                 " s): the evaluation would run no step"};
  return std::nullopt;
}

int SimConfig::stepsPerControl() const {
  const double steps = std::round(1.0 / (actuationHz * timeStep));
  return std::max(1, static_cast<int>(steps));
}

int SimConfig::controlSteps() const {
  const double period = controlPeriod();
  return std::max(0, static_cast<int>(std::round(seconds / period)));
}

std::string_view engineName(Engine e) {
  return e == Engine::Bullet ? "bullet" : "recolab";
}

std::optional<Engine> engineFromName(std::string_view word) {
  for (Engine e : {Engine::Recolab, Engine::Bullet})
    if (word == engineName(e)) return e;
  if (word == kFormerRecolabEngineName) return Engine::Recolab;
  return std::nullopt;
}

std::string_view jointSolverName(JointSolver s) {
  switch (s) {
    case JointSolver::Sweeps:
      return "sweeps";
    case JointSolver::Articulated:
      return "articulated";
    case JointSolver::Direct:
      break;
  }
  return "direct";
}

std::string_view contactPointsName(ContactPoints c) {
  return c == ContactPoints::Persistent ? "persistent" : "fresh";
}

std::string_view bulletContactsName(BulletContacts c) {
  return c == BulletContacts::Bullet ? "bullet" : "robogen";
}

std::string_view bulletSolverName(BulletSolver s) {
  return s == BulletSolver::Sequential ? "sequential" : "dantzig";
}

std::string_view frictionBoundsName(FrictionBounds f) {
  return f == FrictionBounds::Coupled ? "coupled" : "ode";
}

std::string_view partPlacementName(PartPlacement p) {
  switch (p) {
    case PartPlacement::Exact:
      return "exact";
    case PartPlacement::RobogenCapped:
      return "robogen-1mm";
    case PartPlacement::Robogen:
      break;
  }
  return "robogen";
}

std::string_view irHitsName(IrHits h) {
  return h == IrHits::Robogen ? "robogen" : "nearest";
}

Json toJson(const SimConfig& c) {
  return Json{{"engine", engineName(c.engine)},
              {"timeStep", c.timeStep},
              {"actuationHz", c.actuationHz},
              {"seconds", c.seconds},
              {"gravity", c.gravity},
              {"solverIterations", c.solverIterations},
              {"jointIterations", c.jointIterations},
              {"jointSolver", jointSolverName(c.jointSolver)},
              {"contactPoints", contactPointsName(c.contactPoints)},
              {"bulletContacts", bulletContactsName(c.bulletContacts)},
              {"bulletSolver", bulletSolverName(c.bulletSolver)},
              {"frictionBounds", frictionBoundsName(c.frictionBounds)},
              {"partPlacement", partPlacementName(c.partPlacement)},
              {"irHits", irHitsName(c.irHits)},
              {"acosTurnRate", c.acosTurnRate},
              {"selfCollision", c.selfCollision},
              {"holdSteps", c.holdSteps},
              {"startHeight", c.startHeight},
              {"maxLinearVelocity", c.maxLinearVelocity},
              {"maxAngularVelocity", c.maxAngularVelocity},
              {"maxSeparation", c.maxSeparation},
              {"servo",
               {{"maxVelocity", c.servo.maxVelocity},
                {"maxTorque", c.servo.maxTorque},
                {"proportionalGain", c.servo.proportionalGain},
                {"rangeDeg", c.servo.rangeDeg}}},
              {"noise", {{"sensorSigma", c.noise.sensorSigma}, {"motorFraction", c.noise.motorFraction}}}};
}

SimConfig simConfigFromJson(const JsonCursor& c) {
  c.requireObject();
  SimConfig s;
  if (auto f = c.optional("engine"); f && f->getString() == kFormerRecolabEngineName)
    s.engine = Engine::Recolab;  // the engine's name before ReCoLab 0.9.0
  else
    s.engine = choice(c, "engine", s.engine, {Engine::Recolab, Engine::Bullet}, engineName);
  s.timeStep = c.getDouble("timeStep", s.timeStep);
  s.actuationHz = c.getDouble("actuationHz", s.actuationHz);
  s.seconds = c.getDouble("seconds", s.seconds);
  if (auto why = timeProblem(s)) throw FieldError(c.source(), c.path() + "/" + why->first, why->second);
  s.gravity = c.getDoubleIn("gravity", s.gravity, 0.0, 1e3);
  s.solverIterations = static_cast<int>(c.getIntIn("solverIterations", s.solverIterations, 1, 1000));
  s.jointIterations = static_cast<int>(c.getIntIn("jointIterations", s.jointIterations, 1, 100));
  s.jointSolver =
      choice(c, "jointSolver", s.jointSolver,
             {JointSolver::Articulated, JointSolver::Direct, JointSolver::Sweeps}, jointSolverName);
  s.contactPoints = choice(c, "contactPoints", s.contactPoints,
                           {ContactPoints::Fresh, ContactPoints::Persistent}, contactPointsName);
  s.bulletContacts = choice(c, "bulletContacts", s.bulletContacts,
                            {BulletContacts::Robogen, BulletContacts::Bullet}, bulletContactsName);
  s.bulletSolver = choice(c, "bulletSolver", s.bulletSolver,
                          {BulletSolver::Dantzig, BulletSolver::Sequential}, bulletSolverName);
  s.frictionBounds = choice(c, "frictionBounds", s.frictionBounds,
                            {FrictionBounds::Ode, FrictionBounds::Coupled}, frictionBoundsName);
  s.partPlacement =
      choice(c, "partPlacement", s.partPlacement,
             {PartPlacement::Robogen, PartPlacement::Exact, PartPlacement::RobogenCapped}, partPlacementName);
  s.irHits = choice(c, "irHits", s.irHits, {IrHits::Nearest, IrHits::Robogen}, irHitsName);
  if (auto f = c.optional("acosTurnRate")) s.acosTurnRate = f->getBool();
  if (auto f = c.optional("selfCollision")) s.selfCollision = f->getBool();
  s.holdSteps = static_cast<int>(c.getIntIn("holdSteps", s.holdSteps, 0, 1000));
  s.startHeight = c.getDoubleIn("startHeight", s.startHeight, 0.0, 1e3);
  s.maxLinearVelocity = positive(c, "maxLinearVelocity", s.maxLinearVelocity);
  s.maxAngularVelocity = positive(c, "maxAngularVelocity", s.maxAngularVelocity);
  s.maxSeparation = positive(c, "maxSeparation", s.maxSeparation);
  if (auto servo = c.optional("servo")) {
    servo->requireObject();
    s.servo.maxVelocity = servo->getDoubleIn("maxVelocity", s.servo.maxVelocity, 0.0, kInf);
    s.servo.maxTorque = servo->getDoubleIn("maxTorque", s.servo.maxTorque, 0.0, kInf);
    s.servo.proportionalGain = servo->getDoubleIn("proportionalGain", s.servo.proportionalGain, 0.0, kInf);
    s.servo.rangeDeg = servo->getDoubleIn("rangeDeg", s.servo.rangeDeg, 0.0, 180.0);
  }
  if (auto noise = c.optional("noise")) {
    noise->requireObject();
    s.noise.sensorSigma = noise->getDoubleIn("sensorSigma", s.noise.sensorSigma, 0.0, kInf);
    s.noise.motorFraction = noise->getDoubleIn("motorFraction", s.noise.motorFraction, 0.0, 1.0);
  }
  return s;
}

}  // namespace recolab::sim
