// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/evaluate.hpp"

#include <chrono>
#include <exception>
#include <memory>

#include "recolab/body/geometry.hpp"
#include "recolab/sim/model.hpp"

namespace recolab::evolution {

namespace {

EvaluationResult invalid(std::uint64_t id, std::string reason) {
  EvaluationResult r;
  r.robotId = id;
  r.valid = false;
  r.invalidReason = std::move(reason);
  r.score = fitness::Score{};
  return r;
}

fitness::FitnessContext contextFor(const Experiment& e, const robot::Robot& robot, const arena::Goal& goal) {
  fitness::FitnessContext ctx;
  ctx.arena = &e.arena;
  ctx.goal = goal;
  ctx.start = e.arena.start();
  ctx.parts = body::stats(robot.body).parts;
  ctx.footprintRadius = body::assemble(robot.body).footprintRadius();
  ctx.seconds = e.sim.seconds;
  ctx.controlPeriod = e.sim.controlPeriod();
  return ctx;
}

// TR trials with the fitness function; the best trial (first one on ties) counts. Returns the trial index
// or -1 (and sets `why`) if the simulation diverged.
struct TrialsOutcome {
  fitness::Score best;
  int bestTrial = 0;
  bool valid = true;
  std::string invalidReason;
};

TrialsOutcome runTrials(const Experiment& e, const robot::Robot& robot, const brain::BrainGenome& brain,
                        sim::Simulation& sim, const fitness::FitnessContext& ctx, std::uint64_t runSeed) {
  TrialsOutcome out;
  for (int trial = 0; trial < e.fitness.trials; ++trial) {
    auto f = fitness::makeFitness(e.fitness, ctx);
    fitness::Score score;
    if (auto pre = f->precheck()) {
      // Decided without simulating (e.g. too many parts, no A* path): every trial would say the same.
      out.best = *pre;
      out.bestTrial = trial;
      return out;
    }
    sim::EvaluateOptions options;
    options.seed =
        deriveSeed(runSeed, robot.provenance.id, Purpose::Trial, static_cast<std::uint64_t>(trial));
    const sim::EvaluationOutcome o = sim::runEpisode(sim, brain, options, f.get());
    std::string why = o.invalidReason;
    if (o.valid && !(o.seconds > 0.0)) why = "the evaluation simulated no time";
    if (o.valid && why.empty())
      if (auto outside = arena::outsideWalls(e.arena, o.end.x, o.end.y)) why = *outside;
    if (!o.valid || !why.empty()) {
      out.valid = false;
      out.invalidReason = "trial " + std::to_string(trial) + ": " + why;
      return out;
    }
    score = f->score();
    if (trial == 0 || score.fitness > out.best.fitness) {
      out.best = score;
      out.bestTrial = trial;
    }
  }
  return out;
}

}  // namespace

bool EvaluationResult::operator==(const EvaluationResult& o) const {
  if (robotId != o.robotId || valid != o.valid || invalidReason != o.invalidReason || !(score == o.score) ||
      fitnessBeforeLearning != o.fitnessBeforeLearning || learning.has_value() != o.learning.has_value())
    return false;
  return !learning || *learning == *o.learning;
}

Json scoreToJson(const fitness::Score& s) {
  return {{"fitness", s.fitness},
          {"terms", termsToJson(s.terms)},
          {"reachedGoal", s.reachedGoal},
          {"reachTime", s.reachTime}};
}

fitness::Score scoreFromJson(const JsonCursor& c) {
  c.requireObject();
  fitness::Score s;
  s.fitness = c["fitness"].getDouble();
  if (auto t = c.optional("terms")) s.terms = termsFromJson(*t);
  s.reachedGoal = c.getBool("reachedGoal", false);
  s.reachTime = c.getDouble("reachTime", -1.0);
  return s;
}

Json termsToJson(const std::vector<std::pair<std::string, double>>& terms) {
  Json a = Json::array();
  for (const auto& [name, value] : terms) a.push_back(Json::array({name, value}));
  return a;
}

std::vector<std::pair<std::string, double>> termsFromJson(const JsonCursor& c) {
  c.requireArray();
  std::vector<std::pair<std::string, double>> terms;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const JsonCursor t = c.at(i);
    t.requireArray();
    if (t.size() != 2) t.fail("expected [name, value]");
    terms.emplace_back(t.at(0).getString(), t.at(1).getDouble());
  }
  return terms;
}

Json toJson(const EvaluationResult& r) {
  Json j = {{"robotId", r.robotId},
            {"valid", r.valid},
            {"invalidReason", r.invalidReason},
            {"score", scoreToJson(r.score)},
            {"seconds", r.seconds}};
  j["fitnessBeforeLearning"] = r.fitnessBeforeLearning ? Json(*r.fitnessBeforeLearning) : Json(nullptr);
  j["learning"] = r.learning ? learning::toJson(*r.learning) : Json(nullptr);
  return j;
}

EvaluationResult evaluationResultFromJson(const JsonCursor& c) {
  c.requireObject();
  EvaluationResult r;
  const JsonCursor id = c["robotId"];
  if (!id.value().is_number_integer() || id.value().is_number_float()) id.fail("expected a robot id");
  r.robotId = id.value().get<std::uint64_t>();
  r.valid = c.getBool("valid", true);
  r.invalidReason = c.getString("invalidReason", "");
  r.score = scoreFromJson(c["score"]);
  r.seconds = c.getDouble("seconds", 0.0);
  if (c.has("fitnessBeforeLearning") && !c["fitnessBeforeLearning"].value().is_null())
    r.fitnessBeforeLearning = c["fitnessBeforeLearning"].getDouble();
  if (c.has("learning") && !c["learning"].value().is_null())
    r.learning = learning::learningResultFromJson(c["learning"]);
  return r;
}

EvaluationResult evaluateRobot(const Experiment& e, const robot::Robot& robot, std::uint64_t runSeed) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t id = robot.provenance.id;
  EvaluationResult result;
  result.robotId = id;
  try {
    if (auto why = robot::checkRobot(robot, e.body.constraints)) {
      result = invalid(id, *why);
    } else {
      const arena::Goal goal = e.resolvedGoal();
      const fitness::FitnessContext ctx = contextFor(e, robot, goal);
      // One model of the robot for everything below; each trial and learning episode resets the state.
      const auto model = std::make_shared<const sim::Model>(robot, e.arena, e.sim, &e.arena.start());
      sim::Simulation sim(model);

      // Lifetime learning (ReCoAl): fitness before, OLPOMDP, then the learned brain is what gets judged.
      brain::BrainGenome brain = robot.brain;
      bool ok = true;
      if (e.learning.enabled) {
        learning::LearningResult lr;
        if (brain::allWeightsZero(brain)) {
          lr.skipped = true;
          lr.skipReason = "all weights are zero (bootstrapping)";
          lr.learned = brain;
        } else {
          const TrialsOutcome before = runTrials(e, robot, brain, sim, ctx, runSeed);
          if (!before.valid) {
            result = invalid(id, "before learning, " + before.invalidReason);
            ok = false;
          } else {
            result.fitnessBeforeLearning = before.best.fitness;
            // The robot overload lets the "sensor" reward see where the IR sensors point (brain ==
            // robot.brain).
            lr = learning::learn(sim, robot, goal, e.learning, deriveSeed(runSeed, id, Purpose::Learning));
            if (!lr.valid) {
              result = invalid(id, "during learning: " + lr.invalidReason);
              result.learning = lr;
              ok = false;
            } else {
              brain = lr.learned;
            }
          }
        }
        if (ok) result.learning = std::move(lr);
      }
      if (ok) {
        const TrialsOutcome trials = runTrials(e, robot, brain, sim, ctx, runSeed);
        if (!trials.valid) {
          auto learned = std::move(result.learning);
          auto before = result.fitnessBeforeLearning;
          result = invalid(id, trials.invalidReason);
          result.learning = std::move(learned);
          result.fitnessBeforeLearning = before;
        } else {
          result.score = trials.best;
        }
      }
    }
  } catch (const std::exception& ex) {
    // Building or simulating this robot failed: it is invalid, the run goes on.
    result = invalid(id, ex.what());
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

sim::EvaluationOutcome replayRobot(const Experiment& e, const robot::Robot& robot, std::uint64_t runSeed,
                                   bool recordFrames) {
  const arena::Goal goal = e.resolvedGoal();
  const fitness::FitnessContext ctx = contextFor(e, robot, goal);
  const auto model = std::make_shared<const sim::Model>(robot, e.arena, e.sim, &e.arena.start());
  sim::Simulation sim(model);
  const TrialsOutcome trials = runTrials(e, robot, robot.brain, sim, ctx, runSeed);
  sim::EvaluateOptions options;
  options.seed =
      deriveSeed(runSeed, robot.provenance.id, Purpose::Trial, static_cast<std::uint64_t>(trials.bestTrial));
  options.recordSamples = true;
  options.recordFrames = recordFrames;
  auto f = fitness::makeFitness(e.fitness, ctx);
  // The fitness observer may end the evaluation early (goal reached), exactly as during evolution.
  return sim::runEpisode(sim, robot.brain, options, f->precheck() ? nullptr : f.get());
}

}  // namespace recolab::evolution
