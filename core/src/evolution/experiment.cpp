// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "evolution/reachability.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::evolution {

namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "recolab-experiment";
constexpr int kVersion = 1;

std::string num(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}

// Range checks on the decoded value, so experiments built in code (GUI, CLI overrides) get the same
// messages as files. `source` names the file.
void requireAtLeast(const std::string& source, const std::string& path, long long v, long long lo) {
  if (v < lo)
    throw FieldError(source, path, "must be at least " + std::to_string(lo) + ", got " + std::to_string(v));
}

void requireProbability(const std::string& source, const std::string& path, double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw FieldError(source, path, "a probability must be in [0, 1], got " + num(p));
}

void requirePositive(const std::string& source, const std::string& path, double v) {
  if (!(v > 0.0)) throw FieldError(source, path, "must be greater than 0, got " + num(v));
}

bool needsGoal(const fitness::FitnessConfig& f) {
  if (f.name == "distance") return false;
  if (f.name == "nsga2" && f.base == "distance") return false;
  return true;
}

void checkParameters(const Experiment& e, const std::string& source) {
  requireAtLeast(source, "/ea/mu", e.ea.mu, 1);
  requireAtLeast(source, "/ea/lambda", e.ea.lambda, 1);
  if (!e.ea.plus && e.ea.lambda < e.ea.mu)
    throw FieldError(source, "/ea/lambda",
                     "(mu,lambda) selection needs lambda >= mu, got lambda " + std::to_string(e.ea.lambda) +
                         " < mu " + std::to_string(e.ea.mu));
  requireAtLeast(source, "/ea/generations", e.ea.generations, 0);
  requireProbability(source, "/ea/crossoverProbability", e.ea.crossoverProbability);

  requireAtLeast(source, "/body/minParts", e.body.minParts, e.body.initialPartsIncludeCore ? 1 : 0);
  if (e.body.maxParts < e.body.minParts)
    throw FieldError(source, "/body/maxParts",
                     "must not be below minParts (" + std::to_string(e.body.minParts) + "), got " +
                         std::to_string(e.body.maxParts));
  const int smallestBody = e.body.minParts + (e.body.initialPartsIncludeCore ? 0 : 1);
  if (e.body.constraints.maxParts > 0 && smallestBody > e.body.constraints.maxParts)
    throw FieldError(source, "/body/minParts",
                     std::string(e.body.initialPartsIncludeCore ? "" : "with the core, ") +
                         "exceeds the part limit /body/constraints/maxParts (" +
                         std::to_string(e.body.constraints.maxParts) + ")");
  requireAtLeast(source, "/body/constraints/maxSensors", e.body.constraints.maxSensors, 0);
  requireAtLeast(source, "/body/constraints/maxMotors", e.body.constraints.maxMotors, 0);
  requireAtLeast(source, "/body/constraints/maxParts", e.body.constraints.maxParts, 0);
  const auto& m = e.body.mutation;
  const std::pair<const char*, double> bodyProbabilities[] = {
      {"nodeInsertion", m.nodeInsertion},
      {"subtreeRemoval", m.subtreeRemoval},
      {"subtreeDuplication", m.subtreeDuplication},
      {"subtreeSwap", m.subtreeSwap},
      {"nodeRemoval", m.nodeRemoval},
      {"parameterModification", m.parameterModification}};
  for (const auto& [key, p] : bodyProbabilities)
    requireProbability(source, std::string("/body/mutation/") + key, p);
  if (!(m.parameterSigma >= 0.0))
    throw FieldError(source, "/body/mutation/parameterSigma", "must be >= 0, got " + num(m.parameterSigma));
  requireAtLeast(source, "/body/mutation/maxAttempts", m.maxAttempts, 1);

  const auto& b = e.brain.mutation;
  requireProbability(source, "/brain/mutation/probability", b.probability);
  requireProbability(source, "/brain/mutation/addHidden", b.addHidden);
  requireProbability(source, "/brain/mutation/removeHidden", b.removeHidden);
  requireProbability(source, "/brain/mutation/oscillatorProbability", b.oscillatorProbability);
  if (!(b.sigma >= 0.0))
    throw FieldError(source, "/brain/mutation/sigma", "must be >= 0, got " + num(b.sigma));
  requirePositive(source, "/brain/mutation/bound", b.bound);

  if (auto why = sim::timeProblem(e.sim)) throw FieldError(source, "/sim/" + why->first, why->second);

  requireAtLeast(source, "/fitness/trials", e.fitness.trials, 1);
  requirePositive(source, "/fitness/cellSize", e.fitness.cellSize);
  {
    // The goal's reachability (and A* fitness) plans on a grid of these cells over the arena.
    const double cells =
        std::ceil(e.arena.sizeX / e.fitness.cellSize) * std::ceil(e.arena.sizeY / e.fitness.cellSize);
    constexpr double kMaxGridCells = 1e7;
    if (!(cells <= kMaxGridCells))
      throw FieldError(source, "/fitness/cellSize",
                       "cells of " + num(e.fitness.cellSize) + " m over the " + num(e.arena.sizeX) + " x " +
                           num(e.arena.sizeY) + " m arena would make " + num(cells) +
                           " grid cells (at most " + num(kMaxGridCells) + ")");
  }
  const auto names = fitness::fitnessNames();
  if (!names.empty() && std::find(names.begin(), names.end(), e.fitness.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw FieldError(source, "/fitness/name",
                     "unknown fitness '" + e.fitness.name + "' (known: " + known + ")");
  }

  if (e.learning.enabled) {
    requireAtLeast(source, "/learning/episodes", e.learning.episodes, 1);
    requirePositive(source, "/learning/episodeSeconds", e.learning.episodeSeconds);
    if (!(e.learning.alpha >= 0.0))
      throw FieldError(source, "/learning/alpha", "must be >= 0, got " + num(e.learning.alpha));
    if (!(e.learning.beta > 0.0 && e.learning.beta <= 1.0))
      throw FieldError(source, "/learning/beta", "must be in (0, 1], got " + num(e.learning.beta));
    const auto rewards = learning::rewardNames();
    if (!rewards.empty() && std::find(rewards.begin(), rewards.end(), e.learning.reward) == rewards.end())
      throw FieldError(source, "/learning/reward", "unknown reward '" + e.learning.reward + "'");
  }
}

Json constraintsToJson(const body::BodyConstraints& c) {
  return {{"maxSensors", c.maxSensors},
          {"maxMotors", c.maxMotors},
          {"maxParts", c.maxParts},
          {"checkOverlap", c.checkOverlap}};
}

body::BodyConstraints constraintsFromJson(const JsonCursor& c) {
  c.requireObject();
  body::BodyConstraints k;
  k.maxSensors = c.getIntField("maxSensors", k.maxSensors);
  k.maxMotors = c.getIntField("maxMotors", k.maxMotors);
  k.maxParts = c.getIntField("maxParts", k.maxParts);
  k.checkOverlap = c.getBool("checkOverlap", k.checkOverlap);
  return k;
}

fs::path resolveRelative(const std::string& p, const fs::path& baseDir) {
  fs::path path(p);
  if (path.is_relative() && !baseDir.empty()) return baseDir / path;
  return path;
}

}  // namespace

arena::Goal Experiment::resolvedGoal() const {
  if (goal.empty()) {
    if (needsGoal(fitness))
      throw FieldError(name, "/goal", "the fitness '" + fitness.name + "' needs a goal");
    return arena::Goal{"none", arena.start().x, arena.start().y, 0.1};
  }
  return arena::parseGoal(goal, arena);
}

Json toJson(const Experiment& e) {
  Json seeds = Json::array();
  for (const auto& s : e.seedRobots) seeds.push_back(s);
  return {
      {"format", kFormat},
      {"version", kVersion},
      {"name", e.name},
      {"seed", e.seed},
      {"ea",
       {{"mu", e.ea.mu},
        {"lambda", e.ea.lambda},
        {"strategy", e.ea.plus ? "plus" : "comma"},
        {"generations", e.ea.generations},
        {"crossoverProbability", e.ea.crossoverProbability},
        {"evolveBody", e.ea.evolveBody}}},
      {"body",
       {{"model", std::string(body::bodyModelName(e.body.model))},
        {"minParts", e.body.minParts},
        {"maxParts", e.body.maxParts},
        {"initialPartsIncludeCore", e.body.initialPartsIncludeCore},
        {"constraints", constraintsToJson(e.body.constraints)},
        {"mutation", body::toJson(e.body.mutation)}}},
      {"brain", {{"kind", brain::kindName(e.brain.kind)}, {"mutation", brain::toJson(e.brain.mutation)}}},
      {"sim", sim::toJson(e.sim)},
      {"arenaFile", e.arenaFile},
      {"arena", arena::toJson(e.arena)},
      {"goal", e.goal},
      {"fitness", fitness::toJson(e.fitness)},
      {"learning", learning::toJson(e.learning)},
      {"seedRobots", seeds},
  };
}

Experiment experimentFromJson(const JsonCursor& c, const fs::path& baseDir) {
  c.requireObject();
  if (c.has("format") && c["format"].getString() != kFormat)
    c["format"].fail("expected \"" + std::string(kFormat) + "\", got \"" + c["format"].getString() + "\"");
  if (c.has("version") && c["version"].getInt() != kVersion)
    c["version"].fail("unsupported version " + std::to_string(c["version"].getInt()) + " (this build reads " +
                      std::to_string(kVersion) + ")");
  Experiment e;
  (void)c.has("description");  // free text, ignored
  e.name = c.getString("name", e.name);
  if (auto s = c.optional("seed")) {
    if (!s->value().is_number_integer()) s->fail("expected a non-negative integer");
    if (s->value().is_number_unsigned()) {
      e.seed = s->value().get<std::uint64_t>();
    } else {
      const long long v = s->getInt();
      if (v < 0) s->fail("must be a non-negative integer, got " + std::to_string(v));
      e.seed = static_cast<std::uint64_t>(v);
    }
  }
  if (auto ea = c.optional("ea")) {
    ea->requireObject();
    e.ea.mu = ea->getIntField("mu", e.ea.mu);
    e.ea.lambda = ea->getIntField("lambda", e.ea.lambda);
    if (auto s = ea->optional("strategy")) {
      const std::string v = s->getString();
      if (v == "plus")
        e.ea.plus = true;
      else if (v == "comma")
        e.ea.plus = false;
      else
        s->fail("expected \"plus\" for (mu+lambda) or \"comma\" for (mu,lambda), got \"" + v + "\"");
    }
    e.ea.generations = ea->getIntField("generations", e.ea.generations);
    e.ea.crossoverProbability = ea->getDouble("crossoverProbability", e.ea.crossoverProbability);
    e.ea.evolveBody = ea->getBool("evolveBody", e.ea.evolveBody);
  }
  if (auto b = c.optional("body")) {
    b->requireObject();
    if (auto m = b->optional("model")) {
      const std::string name = m->getString();
      auto model = body::bodyModelFromName(name);
      if (!model) m->fail("unknown body model '" + name + "' (expected robogen or recolab-r3)");
      e.body.model = *model;
    }
    e.body.minParts = b->getIntField("minParts", e.body.minParts);
    e.body.maxParts = b->getIntField("maxParts", e.body.maxParts);
    e.body.initialPartsIncludeCore = b->getBool("initialPartsIncludeCore", e.body.initialPartsIncludeCore);
    if (auto k = b->optional("constraints")) e.body.constraints = constraintsFromJson(*k);
    if (auto m = b->optional("mutation")) e.body.mutation = body::bodyMutationConfigFromJson(*m);
  }
  if (auto b = c.optional("brain")) {
    b->requireObject();
    if (auto k = b->optional("kind")) {
      auto kind = brain::brainKindFromName(k->getString());
      if (!kind) k->fail("unknown brain kind \"" + k->getString() + "\" (known: recurrent, ffn)");
      e.brain.kind = *kind;
    }
    if (auto m = b->optional("mutation")) e.brain.mutation = brain::brainMutationConfigFromJson(*m);
  }
  if (auto s = c.optional("sim")) e.sim = sim::simConfigFromJson(*s);
  if (auto a = c.optional("arena")) {
    if (a->value().is_string()) {
      e.arenaFile = a->getString();
      fs::path file;
      try {
        const fs::path rel = resolveRelative(e.arenaFile, baseDir);
        file = fs::exists(rel) ? rel : resolveData(e.arenaFile, "arenas", ".json");
      } catch (const Error& ex) {
        a->fail(ex.what());
      }
      e.arena = arena::loadArena(file);
    } else {
      e.arena = arena::arenaFromJson(*a);
      e.arenaFile = c.getString("arenaFile", e.arena.name);
    }
  } else {
    e.arenaFile = c.getString("arenaFile", e.arenaFile);
    fs::path file;
    try {
      file = resolveData(e.arenaFile, "arenas", ".json");
    } catch (const Error& ex) {
      if (c.has("arenaFile")) c["arenaFile"].fail(ex.what());
      throw;
    }
    e.arena = arena::loadArena(file);
  }
  e.goal = c.getString("goal", e.goal);
  if (auto f = c.optional("fitness")) e.fitness = fitness::fitnessConfigFromJson(*f);
  if (auto l = c.optional("learning")) e.learning = learning::learningConfigFromJson(*l);
  if (auto s = c.optional("seedRobots")) {
    s->requireArray();
    for (std::size_t i = 0; i < s->size(); ++i)
      e.seedRobots.push_back(resolveRelative(s->at(i).getString(), baseDir).string());
  }
  checkParameters(e, c.source());
  return e;
}

Experiment loadExperiment(const fs::path& file) {
  const Json j = readJsonFile(file);
  requireFileKind(j, file.string(), "experiment");
  return decodeDocument(j, file.string(),
                        [&](const JsonCursor& c) { return experimentFromJson(c, file.parent_path()); });
}

void saveExperiment(const fs::path& file, const Experiment& e) {
  writeJsonFile(file, toJson(e));
}

robot::RandomRobotConfig randomRobotConfig(const Experiment& e) {
  robot::RandomRobotConfig rc;
  // randomBody counts the core among a body's parts.
  const int core = e.body.initialPartsIncludeCore ? 0 : 1;
  rc.minParts = e.body.minParts + core;
  rc.maxParts = e.body.maxParts + core;
  rc.brain = e.brain.kind;
  rc.constraints = e.body.constraints;
  rc.brainConfig = e.brain.mutation;
  rc.bodyModel = e.body.model;
  return rc;
}

void validateExperiment(const Experiment& e) {
  const std::string source = e.name;
  checkParameters(e, source);
  if (e.learning.enabled && e.learning.method == "stochastic" &&
      e.brain.kind != brain::BrainKind::FeedForward)
    throw FieldError(source, "/learning/method",
                     "'stochastic' needs the feed-forward brain (brain.kind 'ffn'), not '" +
                         std::string(brain::kindName(e.brain.kind)) + "'");
  if (static_cast<int>(e.seedRobots.size()) > e.ea.mu)
    throw FieldError(source, "/seedRobots",
                     std::to_string(e.seedRobots.size()) +
                         " seed robots do not fit a population of mu = " + std::to_string(e.ea.mu));

  // The goal: named or X,Y, inside the arena, not inside an obstacle, reachable from the start.
  if (needsGoal(e.fitness) || !e.goal.empty()) {
    if (e.goal.empty())
      throw FieldError(source, "/goal", "the fitness '" + e.fitness.name + "' needs a goal");
    arena::Goal g;
    try {
      g = arena::parseGoal(e.goal, e.arena);
    } catch (const Error& ex) {
      throw FieldError(source, "/goal", ex.what());
    }
    const std::string where = "goal '" + e.goal + "' at (" + num(g.x) + ", " + num(g.y) + ")";
    if (std::abs(g.x) > e.arena.sizeX / 2.0 || std::abs(g.y) > e.arena.sizeY / 2.0)
      throw FieldError(source, "/goal", where + " lies outside the arena '" + e.arena.name + "'");
    for (std::size_t i = 0; i < e.arena.obstacles.size(); ++i) {
      if (arena::insideObstacle(e.arena.obstacles[i], g.x, g.y))
        throw FieldError(
            source, "/goal",
            where + " lies inside obstacle " + std::to_string(i) + " of arena '" + e.arena.name + "'");
    }
    if (auto why = detail::unreachableReason(e.arena, e.arena.start(), g, e.fitness.cellSize))
      throw FieldError(source, "/goal", where + " cannot be reached from the start: " + *why);
  }

  // Seed robots load and satisfy the constraints.
  for (std::size_t i = 0; i < e.seedRobots.size(); ++i) {
    const std::string path = "/seedRobots/" + std::to_string(i);
    robot::Robot r;
    try {
      r = robot::loadRobot(e.seedRobots[i]);
    } catch (const Error& ex) {
      throw FieldError(source, path, ex.what());
    }
    if (auto why = robot::checkRobot(r, e.body.constraints))
      throw FieldError(source, path, e.seedRobots[i] + ": " + *why);
    if (r.brain.kind != e.brain.kind)
      throw FieldError(source, path,
                       e.seedRobots[i] + ": brain kind '" + brain::kindName(r.brain.kind) +
                           "' differs from the experiment's '" + brain::kindName(e.brain.kind) + "'");
  }
}

Experiment loadPreset(const std::string& name) {
  const fs::path file = dataFile("presets/" + name + ".json");
  return loadExperiment(file);
}

std::vector<std::string> presetNames() {
  std::set<std::string> names;
  for (const auto& dir : dataDirectories()) {
    std::error_code ec;
    const fs::path p = dir / "presets";
    if (!fs::is_directory(p, ec)) continue;
    for (const auto& entry : fs::directory_iterator(p, ec)) {
      if (entry.path().extension() == ".json") names.insert(entry.path().stem().string());
    }
  }
  return {names.begin(), names.end()};
}

}  // namespace recolab::evolution
