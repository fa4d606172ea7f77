// SPDX-License-Identifier: GPL-3.0-or-later
// SimConfig: derived step counts and the JSON form.

#include "recolab/sim/config.hpp"

#include <gtest/gtest.h>

#include "support/fixtures.hpp"

namespace recolab::sim {
namespace {

TEST(SimConfig, DefaultsAreRoboGensRates) {
  const SimConfig c;
  EXPECT_EQ(c.stepsPerControl(), 8);  // 25 Hz at 5 ms
  EXPECT_EQ(c.controlSteps(), 200);   // 8 s
}

// An enum field of SimConfig: the default's name in the JSON form, another value written by name and read
// back, and an unknown name refused with an error naming the field and the choices.
template <class E>
void expectChoiceField(E SimConfig::*member, const char* key, const char* defaultName, E other,
                       const char* otherName, const char* badJson, const char* choices) {
  SCOPED_TRACE(key);
  SimConfig c;
  EXPECT_EQ(toJson(c).at(key), defaultName);
  c.*member = other;
  EXPECT_EQ(toJson(c).at(key), otherName);
  EXPECT_EQ(simConfigFromJson(JsonCursor(toJson(c), "test")), c);
  try {
    simConfigFromJson(JsonCursor(test::json(badJson), "exp.json"));
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), std::string("/") + key);
    EXPECT_NE(std::string(e.what()).find(choices), std::string::npos) << e.what();
  }
}

TEST(SimConfig, JsonRoundTrip) {
  SimConfig c;
  c.timeStep = 0.002;
  c.actuationHz = 50;
  c.seconds = 12.5;
  c.solverIterations = 7;
  c.startHeight = 0.25;
  c.servo.maxTorque = 0.3;
  c.noise.sensorSigma = 0.02;
  c.noise.motorFraction = 0.1;
  const Json j = toJson(c);
  EXPECT_EQ(simConfigFromJson(JsonCursor(j, "test")), c);
  EXPECT_EQ(c.stepsPerControl(), 10);
  // The engine: ReCoLab's by default, Bullet's when asked for, by name.
  EXPECT_EQ(j.at("engine"), "recolab");
  EXPECT_EQ(SimConfig{}.engine, Engine::Recolab);
  // Its name before ReCoLab 0.9.0 is still read, in JSON and on the command line, and written as today's.
  Json former = j;
  former["engine"] = "robot";
  const SimConfig read = simConfigFromJson(JsonCursor(former, "test"));
  EXPECT_EQ(read.engine, Engine::Recolab);
  EXPECT_EQ(toJson(read).at("engine"), "recolab");
  EXPECT_EQ(engineFromName("robot"), Engine::Recolab);
  EXPECT_EQ(engineFromName("recolab"), Engine::Recolab);
  EXPECT_EQ(engineFromName("bullet"), Engine::Bullet);
  EXPECT_EQ(engineFromName("Robot"), std::nullopt);
  former["engine"] = "robots";
  EXPECT_THROW(simConfigFromJson(JsonCursor(former, "test")), FieldError);
  c.engine = Engine::Bullet;
  EXPECT_EQ(toJson(c).at("engine"), "bullet");
  EXPECT_EQ(simConfigFromJson(JsonCursor(toJson(c), "test")).engine, Engine::Bullet);
  // The bullet engine's contact model: RoboGen's by default, Bullet's own when asked for, by name; its
  // solver: Dantzig's exact LCP by default (physics revision 10), sequential impulses when asked for.
  expectChoiceField(&SimConfig::bulletContacts, "bulletContacts", "robogen", BulletContacts::Bullet, "bullet",
                    R"({"bulletContacts": "ode"})", "\"robogen\" or \"bullet\"");
  expectChoiceField(&SimConfig::bulletSolver, "bulletSolver", "dantzig", BulletSolver::Sequential,
                    "sequential", R"({"bulletSolver": "lemke"})", "\"dantzig\" or \"sequential\"");
}

// Every word table of the settings names each value of its enumeration by exactly one current word, and
// every word, former ones too, reads back as its value; a field written with each value reads back equal.
template <class E, std::size_t N>
void expectCompleteTable(const EnumWord<E> (&table)[N], std::initializer_list<E> values, E SimConfig::*member,
                         const char* key) {
  SCOPED_TRACE(key);
  std::size_t current = 0;
  for (const EnumWord<E>& w : table) {
    EXPECT_EQ(fromWord(table, w.word), w.value) << w.word;
    if (!w.former) ++current;
  }
  EXPECT_EQ(current, values.size());
  for (E v : values) {
    EXPECT_FALSE(wordOf(table, v).empty());
    SimConfig c;
    c.*member = v;
    const Json j = toJson(c);
    EXPECT_EQ(j.at(key), std::string(wordOf(table, v)));
    EXPECT_EQ(simConfigFromJson(JsonCursor(j, "test")), c);
  }
}

TEST(SimConfig, EveryChoiceHasOneWordPerValue) {
  expectCompleteTable(kEngineWords, {Engine::Recolab, Engine::Bullet}, &SimConfig::engine, "engine");
  expectCompleteTable(kJointSolverWords, {JointSolver::Direct, JointSolver::Sweeps, JointSolver::Articulated},
                      &SimConfig::jointSolver, "jointSolver");
  expectCompleteTable(kContactPointsWords, {ContactPoints::Fresh, ContactPoints::Persistent},
                      &SimConfig::contactPoints, "contactPoints");
  expectCompleteTable(kBulletContactsWords, {BulletContacts::Robogen, BulletContacts::Bullet},
                      &SimConfig::bulletContacts, "bulletContacts");
  expectCompleteTable(kBulletSolverWords, {BulletSolver::Dantzig, BulletSolver::Sequential},
                      &SimConfig::bulletSolver, "bulletSolver");
  expectCompleteTable(kFrictionBoundsWords, {FrictionBounds::Ode, FrictionBounds::Coupled},
                      &SimConfig::frictionBounds, "frictionBounds");
  expectCompleteTable(kRowCouplingsWords, {RowCouplings::Schur, RowCouplings::Responses},
                      &SimConfig::rowCouplings, "rowCouplings");
  expectCompleteTable(kPartPlacementWords,
                      {PartPlacement::Robogen, PartPlacement::Exact, PartPlacement::RobogenCapped},
                      &SimConfig::partPlacement, "partPlacement");
  expectCompleteTable(kIrHitsWords, {IrHits::Nearest, IrHits::Robogen}, &SimConfig::irHits, "irHits");
  // The words as the files of every release so far have them.
  EXPECT_EQ(jointSolverFromName("articulated"), JointSolver::Articulated);
  EXPECT_EQ(partPlacementFromName("robogen-1mm"), PartPlacement::RobogenCapped);
  EXPECT_EQ(irHitsFromName("robogen"), IrHits::Robogen);
  EXPECT_EQ(frictionBoundsFromName("Ode"), std::nullopt);
  EXPECT_EQ(rowCouplingsFromName("responses"), RowCouplings::Responses);
  expectChoiceField(&SimConfig::jointSolver, "jointSolver", "articulated", JointSolver::Sweeps, "sweeps",
                    R"({"jointSolver": "exact"})", R"("articulated", "direct" or "sweeps")");
}

TEST(SimConfig, BadFieldsNameTheField) {
  const Json j = test::json(R"({"servo": {"maxTorque": -1}})");
  try {
    simConfigFromJson(JsonCursor(j, "exp.json"));
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/servo/maxTorque");
    EXPECT_EQ(e.source(), "exp.json");
  }
  EXPECT_THROW(simConfigFromJson(JsonCursor(test::json(R"({"timeStep": 0})"), "x")), FieldError);
  EXPECT_THROW(simConfigFromJson(JsonCursor(test::json(R"({"solverIterations": 0})"), "x")), FieldError);
  try {
    simConfigFromJson(JsonCursor(test::json(R"({"engine": "ode"})"), "exp.json"));
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.path(), "/engine");
    EXPECT_NE(std::string(e.what()).find("\"recolab\" or \"bullet\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace recolab::sim
