// SPDX-License-Identifier: GPL-3.0-or-later
// Experiment files: JSON round-trip, presets against the thesis tables, and clear errors (naming the field)
// for malformed files and impossible parameters before any work starts.

#include "recolab/evolution/experiment.hpp"

#include <gtest/gtest.h>

#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/robot/robot.hpp"
#include "support/fixtures.hpp"

namespace recolab::evolution {
namespace {

Experiment parse(const std::string& text, const std::string& source = "exp.json") {
  const Json j = parseJson(text, source);
  return experimentFromJson(JsonCursor(j, source), test::sourceDir());
}

// As a file is read: unknown keys are reported.
Experiment parseStrict(const std::string& text, const std::string& source = "exp.json") {
  const Json j = parseJson(text, source);
  return decodeDocument(j, source,
                        [](const JsonCursor& c) { return experimentFromJson(c, test::sourceDir()); });
}

using test::expectError;

TEST(Experiment, JsonRoundTrip) {
  Experiment e = loadPreset("ch5");
  e.seed = 0xFFFFFFFFFFFFFFF0ULL;  // full 64-bit seeds survive
  e.ea.plus = false;
  e.ea.lambda = 12;
  e.ea.crossoverProbability = 0.25;
  e.ea.evolveBody = false;
  e.body.constraints.maxParts = 20;
  e.body.constraints.checkOverlap = false;
  e.sim.seconds = 3.5;
  e.fitness.trials = 3;
  e.seedRobots = {"/tmp/a.json"};
  const Json j = toJson(e);
  EXPECT_EQ(experimentFromJson(JsonCursor(j, "x")), e);
  // And through text, as stored in files and the run database.
  const Json k = parseJson(j.dump());
  EXPECT_EQ(experimentFromJson(JsonCursor(k, "x")), e);
  // Saved and loaded.
  const auto file = test::scratchDir("experiment-roundtrip") / "e.json";
  saveExperiment(file, e);
  EXPECT_EQ(loadExperiment(file), e);
}

TEST(Experiment, ArenaByNameIsLoadedInline) {
  const Experiment e = parse(R"({"arena": "thesis-obstacles", "goal": "C", "fitness": {"name": "goal"}})");
  EXPECT_EQ(e.arenaFile, "thesis-obstacles");
  EXPECT_EQ(e.arena.name, "thesis-obstacles");
  EXPECT_EQ(e.arena.goals.size(), 3u);
  EXPECT_EQ(e.resolvedGoal().name, "C");
  EXPECT_NO_THROW(validateExperiment(e));
}

TEST(Presets, MatchTheThesisTables) {
  const auto names = presetNames();
  for (const char* n : {"ch3", "ch4", "ch5", "default"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;

  // Table XI.
  const Experiment c3 = loadPreset("ch3");
  EXPECT_EQ(c3.ea.mu, 20);
  EXPECT_EQ(c3.ea.lambda, 20);
  EXPECT_TRUE(c3.ea.plus);
  EXPECT_EQ(c3.ea.generations, 100);
  EXPECT_EQ(c3.brain.mutation.probability, 0.3);
  EXPECT_EQ(c3.brain.mutation.sigma, 0.7);
  EXPECT_EQ(c3.brain.mutation.bound, 3.0);
  EXPECT_EQ(c3.body.minParts, 2);
  EXPECT_EQ(c3.body.maxParts, 10);
  for (double p :
       {c3.body.mutation.nodeInsertion, c3.body.mutation.subtreeRemoval, c3.body.mutation.subtreeDuplication,
        c3.body.mutation.subtreeSwap, c3.body.mutation.nodeRemoval, c3.body.mutation.parameterModification})
    EXPECT_EQ(p, 0.1);
  EXPECT_EQ(c3.fitness.name, "distance");
  EXPECT_EQ(c3.sim.seconds, 8.0);

  // Table XIV.
  const Experiment c4 = loadPreset("ch4");
  EXPECT_EQ(c4.ea.mu, 40);
  EXPECT_EQ(c4.ea.lambda, 40);
  EXPECT_EQ(c4.brain.mutation.probability, 0.3);
  EXPECT_EQ(c4.brain.mutation.sigma, 0.7);
  EXPECT_EQ(c4.brain.mutation.bound, 3.0);
  EXPECT_EQ(c4.body.mutation.nodeInsertion, 0.3);
  EXPECT_EQ(c4.body.mutation.subtreeRemoval, 0.3);
  EXPECT_EQ(c4.body.mutation.subtreeDuplication, 0.1);
  EXPECT_EQ(c4.body.mutation.subtreeSwap, 0.3);
  EXPECT_EQ(c4.body.mutation.nodeRemoval, 0.3);
  EXPECT_EQ(c4.body.mutation.parameterModification, 0.3);
  EXPECT_EQ(c4.sim.seconds, 100.0);
  EXPECT_EQ(c4.arena.name, "thesis-obstacles");
  EXPECT_NO_THROW(validateExperiment(c4));

  // Section 5.2.3.5: Table XIV with up to 15 initial parts, insertion 0.5, learning on, 50 s.
  const Experiment c5 = loadPreset("ch5");
  EXPECT_EQ(c5.body.maxParts, 15);
  EXPECT_EQ(c5.body.mutation.nodeInsertion, 0.5);
  EXPECT_EQ(c5.body.mutation.subtreeDuplication, 0.1);
  EXPECT_TRUE(c5.learning.enabled);
  EXPECT_EQ(c5.learning.episodes, 3000);
  EXPECT_EQ(c5.learning.episodeSeconds, 50.0);
  EXPECT_EQ(c5.learning.beta, 0.95);
  EXPECT_EQ(c5.sim.seconds, 50.0);
  EXPECT_EQ(c5.brain.kind, brain::BrainKind::FeedForward);
  const arena::Goal g = c5.resolvedGoal();
  EXPECT_EQ(g.x, 1.4);  // chapter 5's point A
  EXPECT_EQ(g.y, -1.4);
  EXPECT_NO_THROW(validateExperiment(c5));

  EXPECT_NO_THROW(validateExperiment(loadPreset("default")));
  EXPECT_THROW(loadPreset("no-such-preset"), Error);
}

// RoboGen's numInitialParts (the thesis's Table XI "2:10") counts the parts added to the core: RoboGen's
// Mutator::growBodyRandomly draws N in [min, max] and inserts N parts. ReCoLab 0.2.0 counted the core.
TEST(Experiment, InitialPartsCountThePartsBesidesTheCoreAsRoboGenDoes) {
  Experiment e = loadPreset("ch3");
  EXPECT_FALSE(e.body.initialPartsIncludeCore);
  e.body.minParts = e.body.maxParts = 3;
  Rng rng(7);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(body::stats(robot::randomRobot(rng, randomRobotConfig(e)).body).parts, 4) << "robot " << i;
  e.body.initialPartsIncludeCore = true;
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(body::stats(robot::randomRobot(rng, randomRobotConfig(e)).body).parts, 3) << "robot " << i;
  // Core only: zero added parts is a valid RoboGen range, not with the core counted.
  e.body.minParts = e.body.maxParts = 0;
  e.body.initialPartsIncludeCore = false;
  EXPECT_NO_THROW(validateExperiment(e));
  e.body.initialPartsIncludeCore = true;
  EXPECT_THROW(validateExperiment(e), FieldError);
}

TEST(Experiment, InitialPartsCountingRoundTrips) {
  Experiment e = loadPreset("ch4");
  e.body.initialPartsIncludeCore = true;
  const Json j = toJson(e);
  EXPECT_EQ(j["body"]["initialPartsIncludeCore"], true);
  EXPECT_TRUE(experimentFromJson(JsonCursor(j, "exp.json")).body.initialPartsIncludeCore);
}

// A run stored by ReCoLab 0.2.0 (revision 5, before the field existed) counted the core, and resumes so.
TEST(Experiment, StoredRunsWithoutTheCountingKeepCountingTheCore) {
  const auto store =
      RunStore::open(test::sourceDir() / "tests/data/runs/revision5-robot-full.db", /*readOnly=*/true);
  EXPECT_TRUE(store.experiment().body.initialPartsIncludeCore);
}

TEST(ExperimentErrors, StochasticLearningNeedsTheFeedForwardBrain) {
  Experiment e = loadPreset("ch5");
  e.learning.method = "stochastic";
  EXPECT_NO_THROW(validateExperiment(e));
  e.brain.kind = brain::BrainKind::Recurrent;
  try {
    validateExperiment(e);
    ADD_FAILURE() << "a recurrent brain with stochastic learning was accepted";
  } catch (const FieldError& err) {
    EXPECT_EQ(err.path(), "/learning/method");
  }
  e.learning.enabled = false;  // not learning: the method does not matter
  EXPECT_NO_THROW(validateExperiment(e));
}

// An episode shorter than one control period would run no step: refused when learning is on (at the
// episode's field), whatever it is when learning is off.
TEST(ExperimentErrors, LearningEpisodesRunAtLeastOneControlStep) {
  Experiment e = loadPreset("ch5");
  e.learning.episodeSeconds = e.sim.controlPeriod();  // exactly one control step
  EXPECT_NO_THROW(validateExperiment(e));
  e.learning.episodeSeconds = 0.4 * e.sim.controlPeriod();  // rounds to none
  try {
    validateExperiment(e);
    ADD_FAILURE() << "an episode of no control step was accepted";
  } catch (const FieldError& err) {
    EXPECT_EQ(err.path(), "/learning/episodeSeconds");
    EXPECT_NE(std::string(err.what()).find("shorter than one control period (0.04 s)"), std::string::npos)
        << err.what();
  }
  e.learning.enabled = false;
  EXPECT_NO_THROW(validateExperiment(e));
}

TEST(ExperimentErrors, MalformedFilesNameTheLocation) {
  expectError([] { parse("{\"ea\": {\"mu\": 3,", "broken.json"); }, {"broken.json:1:"});
  expectError([] { parse(R"({"ea": {"mu": "many"}})"); }, {"exp.json", "/ea/mu"});
  expectError([] { parse(R"({"ea": {"strategy": "sideways"}})"); }, {"/ea/strategy", "sideways"});
  expectError([] { parse(R"({"brain": {"kind": "quantum"}})"); }, {"/brain/kind", "quantum"});
  expectError([] { parse(R"({"arena": "no-such-arena"})"); }, {"/arena", "no-such-arena"});
  expectError([] { parse(R"({"format": "recolab-robot"})"); }, {"/format"});
  expectError([] { parse(R"({"seed": -3})"); }, {"/seed"});
}

TEST(ExperimentErrors, ImpossibleParametersNameTheField) {
  expectError([] { parse(R"({"ea": {"mu": 0}})"); }, {"/ea/mu", "at least 1", "got 0"});
  expectError([] { parse(R"({"ea": {"lambda": 0}})"); }, {"/ea/lambda"});
  expectError([] { parse(R"({"ea": {"mu": 10, "lambda": 5, "strategy": "comma"}})"); },
              {"/ea/lambda", "lambda >= mu"});
  expectError([] { parse(R"({"ea": {"crossoverProbability": 1.5}})"); }, {"/ea/crossoverProbability", "1.5"});
  expectError([] { parse(R"({"body": {"mutation": {"nodeInsertion": 1.2}}})"); },
              {"/body/mutation/nodeInsertion"});
  expectError([] { parse(R"({"brain": {"mutation": {"probability": 2}}})"); },
              {"/brain/mutation/probability"});
  expectError([] { parse(R"({"body": {"minParts": 8, "maxParts": 3}})"); }, {"/body/maxParts"});
  expectError([] { parse(R"({"fitness": {"name": "happiness"}})"); }, {"/fitness", "happiness"});
  expectError([] { parse(R"({"fitness": {"trials": 0}})"); }, {"/fitness/trials"});

  // Experiments built in code (GUI, CLI overrides) get the same checks from validateExperiment.
  Experiment e = loadPreset("default");
  e.ea.mu = 0;
  expectError([&] { validateExperiment(e); }, {"/ea/mu"});
  e = loadPreset("default");
  e.body.mutation.subtreeSwap = 1.01;
  expectError([&] { validateExperiment(e); }, {"/body/mutation/subtreeSwap"});
  e = loadPreset("default");
  e.fitness.name = "happiness";
  expectError([&] { validateExperiment(e); }, {"/fitness/name", "happiness"});
}

TEST(ExperimentErrors, IntegersBeyondIntAreRefusedNotWrapped) {
  // 4294967297 = 2^32 + 1 once wrapped to 1 (mu = 1 ran without a word).
  expectError([] { parse(R"({"ea": {"mu": 4294967297}})"); }, {"/ea/mu", "out of range", "4294967297"});
  expectError([] { parse(R"({"ea": {"lambda": 4294967306}})"); }, {"/ea/lambda", "out of range"});
  expectError([] { parse(R"({"ea": {"generations": 4294967396}})"); }, {"/ea/generations", "out of range"});
  expectError([] { parse(R"({"body": {"maxParts": 4294967306}})"); }, {"/body/maxParts", "out of range"});
  expectError([] { parse(R"({"body": {"constraints": {"maxMotors": -4294967295}}})"); },
              {"maxMotors", "out of range"});
  // The largest int still reads as itself.
  EXPECT_EQ(parse(R"({"ea": {"generations": 2147483647}})").ea.generations, 2147483647);
}

TEST(ExperimentErrors, UnknownKeysNameTheNearestKnownOne) {
  expectError([] { parseStrict(R"({"ea": {"muu": 7}})"); },
              {"exp.json: /ea/muu: unknown key 'muu'", "'mu'?"});
  expectError([] { parseStrict(R"({"sim": {"timestep": 0.01}})"); }, {"/sim/timestep", "'timeStep'?"});
  expectError([] { parseStrict(R"({"arena": {"size": [4, 4], "wal": {"height": 1}}})"); },
              {"/arena/wal", "'wall'?"});
  expectError([] { parseStrict(R"({"learning": {"enabeld": true}})"); }, {"/learning/enabeld", "'enabled'?"});
  expectError([] { parseStrict(R"({"body": {"mutation": {"nodeInsert": 0.1}}})"); },
              {"/body/mutation/nodeInsert", "'nodeInsertion'?"});
  expectError([] { parseStrict(R"({"brain": {"mutation": {"sigmaa": 0.1}}})"); },
              {"/brain/mutation/sigmaa", "'sigma'?"});
  expectError([] { parseStrict(R"({"body": {"constraints": {"maxMotor": 3}}})"); }, {"'maxMotors'?"});
  expectError([] { parseStrict(R"({"fitness": {"name": "distance", "trails": 2}})"); },
              {"/fitness/trails", "'trials'?"});
  // Nothing near: the known keys are listed.
  expectError([] { parseStrict(R"({"ea": {"zzzzzzzz": 1}})"); },
              {"/ea/zzzzzzzz", "known keys here:", "lambda"});
  // Free text is allowed where documented.
  EXPECT_NO_THROW(parseStrict(R"({"description": "anything", "ea": {"mu": 2, "lambda": 2}})"));

  // Lenient: a warning naming the same, and the run goes on with the known keys.
  std::vector<std::string> warnings;
  setInputWarningHandler([&](const std::string& w) { warnings.push_back(w); });
  setLenientInputs(true);
  Experiment e;
  EXPECT_NO_THROW(e = parseStrict(R"({"ea": {"muu": 7, "mu": 3, "lambda": 3}})"));
  setLenientInputs(false);
  setInputWarningHandler({});
  EXPECT_EQ(e.ea.mu, 3);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("/ea/muu"), std::string::npos) << warnings[0];
}

TEST(ExperimentErrors, TimeFieldsMustMakeAMeaningfulEvaluation) {
  expectError([] { parse(R"({"sim": {"seconds": 1e9}})"); }, {"/sim/seconds", "(0, 3600]", "1e+09"});
  expectError([] { parse(R"({"sim": {"timeStep": 1e-300}})"); }, {"/sim/timeStep", "[1e-05, 0.1]"});
  expectError([] { parse(R"({"sim": {"actuationHz": 1e-300}})"); }, {"/sim/actuationHz", "[0.1, 1000]"});
  // Shorter than one control period (8 steps of 5 ms): it would simulate nothing and count as valid.
  expectError([] { parse(R"({"sim": {"seconds": 0.01}})"); }, {"/sim/seconds", "no step"});
  EXPECT_EQ(parse(R"({"sim": {"seconds": 0.04}})").sim.controlSteps(), 1);
  Experiment e = loadPreset("default");
  e.sim.seconds = 1e9;  // built in code, e.g. a CLI override
  expectError([&] { validateExperiment(e); }, {"/sim/seconds"});
}

TEST(ExperimentErrors, PlanningGridAndArenaSizeAreBounded) {
  // 4 m / 1e-5 m = 400,000 cells a side: 1.6e11 cells were once allocated for the reachability check.
  expectError([] { parse(R"({"fitness": {"name": "distance", "cellSize": 1e-5}})"); },
              {"/fitness/cellSize", "1.6e+11 grid cells"});
  EXPECT_NO_THROW(parse(R"({"fitness": {"name": "distance", "cellSize": 0.002}})"));  // 4e6 cells
  expectError([] { parse(R"({"arena": {"size": [1e300, 4]}})"); }, {"/arena/size", "must be in (0, 1000] m"});
}

TEST(ExperimentErrors, AFileOfAnotherKindIsNamed) {
  expectError([] { loadExperiment(test::sourceDir() / "examples/spider.json"); },
              {"spider.json is a robot file, not an experiment"});
  expectError([] { arena::loadArena(test::sourceDir() / "presets/default.json"); },
              {"default.json is an experiment file, not an arena"});
  expectError([] { robot::loadRobot(test::sourceDir() / "arenas/open.json"); },
              {"open.json is an arena file, not a robot"});
  expectError([] { arena::loadArena(test::sourceDir() / "examples/spider.robogen.json"); },
              {"is a RoboGen robot file, not an arena"});
}

TEST(ExperimentErrors, GoalProblemsAreFoundBeforeWork) {
  // No goal for a goal-based fitness.
  Experiment e = parse(R"({"arena": "open", "fitness": {"name": "goal"}})");
  expectError([&] { validateExperiment(e); }, {"/goal", "needs a goal"});
  // Unknown goal name.
  e.goal = "Z";
  expectError([&] { validateExperiment(e); }, {"/goal", "Z"});
  // Outside the arena.
  e.goal = "5,0";
  expectError([&] { validateExperiment(e); }, {"/goal", "outside"});

  // Inside an obstacle: the centre of thesis-obstacles' wide wall at (0, -0.8).
  Experiment o = parse(R"({"arena": "thesis-obstacles", "goal": "0,-0.8", "fitness": {"name": "astar"}})");
  expectError([&] { validateExperiment(o); }, {"/goal", "inside obstacle 0"});

  // Unreachable: a goal boxed in by four obstacles.
  Experiment u = parse(R"({
    "arena": {"name": "boxed", "size": [4, 4], "goals": [{"name": "G", "x": 1.0, "y": 1.0, "radius": 0.1}],
              "obstacles": [{"x": 1.0, "y": 1.3, "size": [0.7, 0.1, 0.2]}, {"x": 1.0, "y": 0.7, "size": [0.7, 0.1, 0.2]},
                            {"x": 0.7, "y": 1.0, "size": [0.1, 0.7, 0.2]}, {"x": 1.3, "y": 1.0, "size": [0.1, 0.7, 0.2]}]},
    "goal": "G", "fitness": {"name": "goal"}})");
  expectError([&] { validateExperiment(u); }, {"/goal", "cannot be reached"});
  // Opening one side makes it reachable.
  u.arena.obstacles.pop_back();
  EXPECT_NO_THROW(validateExperiment(u));
}

TEST(ExperimentErrors, SeedRobotsMustLoadAndFit) {
  Experiment e = loadPreset("default");
  e.seedRobots = {"/nonexistent/robot.json"};
  expectError([&] { validateExperiment(e); }, {"/seedRobots/0", "robot.json"});
  e.seedRobots.assign(static_cast<std::size_t>(e.ea.mu + 1), "x.json");
  expectError([&] { validateExperiment(e); }, {"/seedRobots", "mu"});
}

}  // namespace
}  // namespace recolab::evolution
