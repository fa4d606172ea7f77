// SPDX-License-Identifier: GPL-3.0-or-later
// Simulation settings: derived step counts and the JSON form (every field optional, defaults are RoboGen's).

#include "recolab/sim/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "recolab/common/text.hpp"

namespace recolab::sim {

namespace {
// A finite field in `range` (a limit of 0 or of infinity would make the divergence check meaningless).
double finiteIn(const JsonCursor& c, std::string_view key, double fallback, const ValueRange& range) {
  auto f = c.optional(key);
  if (!f) return fallback;
  const double v = f->getDouble();
  if (const std::string why = range.problem(v); !why.empty()) f->fail(why);
  if (!std::isfinite(v)) f->fail("must be a finite number, got " + f->value().dump());
  return v;
}
// A field naming one of the values of `table` (a former word too); the error lists the current words.
template <typename E, std::size_t N>
E choice(const JsonCursor& c, std::string_view key, E fallback, const EnumWord<E> (&table)[N]) {
  auto f = c.optional(key);
  if (!f) return fallback;
  const std::string word = f->getString();
  if (auto v = fromWord(table, word)) return *v;
  f->fail("must be " + wordList(table) + ", got \"" + word + "\"");
  return fallback;
}
}  // namespace

std::optional<std::pair<std::string, std::string>> timeProblem(const SimConfig& c) {
  if (std::string why = ranges::kTimeStep.problem(c.timeStep, false, "s"); !why.empty())
    return std::pair{std::string("timeStep"), std::move(why)};
  if (std::string why = ranges::kActuationHz.problem(c.actuationHz, false, "Hz"); !why.empty())
    return std::pair{std::string("actuationHz"), std::move(why)};
  if (std::string why = ranges::kSeconds.problem(c.seconds, false, "s"); !why.empty())
    return std::pair{std::string("seconds"), std::move(why)};
  if (c.controlSteps() < 1)
    return std::pair{std::string("seconds"),
                     formatNumber(c.seconds) + " s is shorter than one control period (" +
                         formatNumber(c.controlPeriod()) + " s): the evaluation would run no step"};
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
              {"rowCouplings", rowCouplingsName(c.rowCouplings)},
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
  s.engine = choice(c, "engine", s.engine, kEngineWords);
  s.timeStep = c.getDouble("timeStep", s.timeStep);
  s.actuationHz = c.getDouble("actuationHz", s.actuationHz);
  s.seconds = c.getDouble("seconds", s.seconds);
  if (auto why = timeProblem(s)) throw FieldError(c.source(), c.path() + "/" + why->first, why->second);
  s.gravity = c.getDoubleIn("gravity", s.gravity, ranges::kGravity);
  s.solverIterations =
      static_cast<int>(c.getIntIn("solverIterations", s.solverIterations, ranges::kSolverIterations));
  s.jointIterations =
      static_cast<int>(c.getIntIn("jointIterations", s.jointIterations, ranges::kJointIterations));
  s.jointSolver = choice(c, "jointSolver", s.jointSolver, kJointSolverWords);
  s.contactPoints = choice(c, "contactPoints", s.contactPoints, kContactPointsWords);
  s.bulletContacts = choice(c, "bulletContacts", s.bulletContacts, kBulletContactsWords);
  s.bulletSolver = choice(c, "bulletSolver", s.bulletSolver, kBulletSolverWords);
  s.frictionBounds = choice(c, "frictionBounds", s.frictionBounds, kFrictionBoundsWords);
  s.rowCouplings = choice(c, "rowCouplings", s.rowCouplings, kRowCouplingsWords);
  s.partPlacement = choice(c, "partPlacement", s.partPlacement, kPartPlacementWords);
  s.irHits = choice(c, "irHits", s.irHits, kIrHitsWords);
  if (auto f = c.optional("acosTurnRate")) s.acosTurnRate = f->getBool();
  if (auto f = c.optional("selfCollision")) s.selfCollision = f->getBool();
  s.holdSteps = static_cast<int>(c.getIntIn("holdSteps", s.holdSteps, ranges::kHoldSteps));
  s.startHeight = c.getDoubleIn("startHeight", s.startHeight, ranges::kStartHeight);
  s.maxLinearVelocity = finiteIn(c, "maxLinearVelocity", s.maxLinearVelocity, ranges::kDivergenceLimit);
  s.maxAngularVelocity = finiteIn(c, "maxAngularVelocity", s.maxAngularVelocity, ranges::kDivergenceLimit);
  s.maxSeparation = finiteIn(c, "maxSeparation", s.maxSeparation, ranges::kDivergenceLimit);
  if (auto servo = c.optional("servo")) {
    servo->requireObject();
    s.servo.maxVelocity = servo->getDoubleIn("maxVelocity", s.servo.maxVelocity, ranges::kServoLimit);
    s.servo.maxTorque = servo->getDoubleIn("maxTorque", s.servo.maxTorque, ranges::kServoLimit);
    s.servo.proportionalGain =
        servo->getDoubleIn("proportionalGain", s.servo.proportionalGain, ranges::kServoLimit);
    s.servo.rangeDeg = servo->getDoubleIn("rangeDeg", s.servo.rangeDeg, ranges::kServoRangeDeg);
  }
  if (auto noise = c.optional("noise")) {
    noise->requireObject();
    s.noise.sensorSigma = noise->getDoubleIn("sensorSigma", s.noise.sensorSigma, ranges::kSensorSigma);
    s.noise.motorFraction =
        noise->getDoubleIn("motorFraction", s.noise.motorFraction, ranges::kMotorFraction);
  }
  return s;
}

}  // namespace recolab::sim
