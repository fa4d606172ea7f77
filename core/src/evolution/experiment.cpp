// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "evolution/parameter_checks.hpp"
#include "evolution/reachability.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/common/text.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/revisions.hpp"

namespace recolab::evolution {

namespace {

namespace fs = std::filesystem;

constexpr const char* kExperimentFormat = "recolab-experiment";
constexpr int kExperimentVersion = 1;

// The parameters' own checks (ranges from the parameter table, checks between fields), first problem thrown,
// so experiments built in code (GUI, CLI overrides) get the same messages as files. `source` names the file.
void checkParameters(const Experiment& e, const std::string& source) {
  const std::vector<FieldError> problems = detail::parameterProblems(e, source);
  if (!problems.empty()) throw problems.front();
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
    if (fitness::needsGoal(fitness))
      throw FieldError(name, "/goal", "the fitness '" + fitness.name + "' needs a goal");
    return arena::Goal{"none", arena.start().x, arena.start().y, 0.1};
  }
  return arena::parseGoal(goal, arena);
}

Json toJson(const Experiment& e) {
  Json seeds = Json::array();
  for (const auto& s : e.seedRobots) seeds.push_back(s);
  return {
      {"format", kExperimentFormat},
      {"version", kExperimentVersion},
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

Experiment detail::decodeExperiment(const JsonCursor& c, const fs::path& baseDir) {
  c.requireObject();
  if (c.has("format") && c["format"].getString() != kExperimentFormat)
    c["format"].fail("expected \"" + std::string(kExperimentFormat) + "\", got \"" + c["format"].getString() +
                     "\"");
  if (c.has("version") && c["version"].getInt() != kExperimentVersion)
    c["version"].fail("unsupported version " + std::to_string(c["version"].getInt()) + " (this build reads " +
                      std::to_string(kExperimentVersion) + ")");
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
  return e;
}

Experiment experimentFromJson(const JsonCursor& c, const fs::path& baseDir) {
  Experiment e = detail::decodeExperiment(c, baseDir);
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
  const std::vector<FieldError> problems = experimentProblems(e);
  if (!problems.empty()) throw problems.front();
}

std::vector<FieldError> experimentProblems(const Experiment& e) {
  const std::string source = e.name;
  std::vector<FieldError> out = detail::parameterProblems(e, source);
  auto add = [&](const std::string& path, const std::string& reason) {
    for (const FieldError& f : out)
      if (f.path() == path) return;
    out.emplace_back(source, path, reason);
  };
  if (e.learning.enabled && learning::isStochastic(e.learning.method) &&
      e.brain.kind != brain::BrainKind::FeedForward)
    add("/learning/method", "'stochastic' needs the feed-forward brain (brain.kind 'ffn'), not '" +
                                std::string(brain::kindName(e.brain.kind)) + "'");
  if (static_cast<int>(e.seedRobots.size()) > e.ea.mu)
    add("/seedRobots", std::to_string(e.seedRobots.size()) +
                           " seed robots do not fit a population of mu = " + std::to_string(e.ea.mu));

  // The goal: named or X,Y, inside the arena, not inside an obstacle, reachable from the start.
  [&] {
    if (!fitness::needsGoal(e.fitness) && e.goal.empty()) return;
    if (e.goal.empty()) return add("/goal", "the fitness '" + e.fitness.name + "' needs a goal");
    arena::Goal g;
    try {
      g = arena::parseGoal(e.goal, e.arena);
    } catch (const Error& ex) {
      return add("/goal", ex.what());
    }
    const std::string where =
        "goal '" + e.goal + "' at (" + formatNumber(g.x) + ", " + formatNumber(g.y) + ")";
    if (std::abs(g.x) > e.arena.sizeX / 2.0 || std::abs(g.y) > e.arena.sizeY / 2.0)
      return add("/goal", where + " lies outside the arena '" + e.arena.name + "'");
    for (std::size_t i = 0; i < e.arena.obstacles.size(); ++i) {
      if (arena::insideObstacle(e.arena.obstacles[i], g.x, g.y))
        return add("/goal",
                   where + " lies inside obstacle " + std::to_string(i) + " of arena '" + e.arena.name + "'");
    }
    // The planning grid must be sane before A* runs on it.
    for (const FieldError& f : out)
      if (f.path() == "/fitness/cellSize") return;
    if (auto why = detail::unreachableReason(e.arena, e.arena.start(), g, e.fitness.cellSize))
      add("/goal", where + " cannot be reached from the start: " + *why);
  }();

  // Seed robots load and satisfy the constraints.
  for (std::size_t i = 0; i < e.seedRobots.size(); ++i) {
    const std::string path = "/seedRobots/" + std::to_string(i);
    robot::Robot r;
    try {
      r = robot::loadRobot(e.seedRobots[i]);
    } catch (const Error& ex) {
      add(path, ex.what());
      continue;
    }
    if (auto why = robot::checkRobot(r, e.body.constraints)) {
      add(path, e.seedRobots[i] + ": " + *why);
      continue;
    }
    if (r.brain.kind != e.brain.kind)
      add(path, e.seedRobots[i] + ": brain kind '" + brain::kindName(r.brain.kind) +
                    "' differs from the experiment's '" + brain::kindName(e.brain.kind) + "'");
  }
  return out;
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

Experiment storedExperimentFromJson(const JsonCursor& c, int physicsRevision, bool recolab3Bodies) {
  Experiment e = experimentFromJson(c);
  const Json& j = c.value();
  const Json none = Json::object();
  const auto member = [&](const char* key) -> const Json& {
    return j.is_object() && j.contains(key) && j.at(key).is_object() ? j.at(key) : none;
  };
  sim::applyRevision(e.sim, member("sim"), physicsRevision, recolab3Bodies);
  if (!member("body").contains("model") && recolab3Bodies) e.body.model = body::BodyModel::Recolab3;
  if (!member("body").contains("initialPartsIncludeCore")) e.body.initialPartsIncludeCore = true;
  return e;
}

}  // namespace recolab::evolution
