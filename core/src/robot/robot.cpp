// SPDX-License-Identifier: GPL-3.0-or-later
// Robots: ReCoLab's own JSON format, random robots, validity checks, and file loading (either format).

#include "recolab/robot/robot.hpp"

#include "recolab/body/mutation.hpp"
#include "recolab/robot/robogen_text.hpp"

namespace recolab::robot {

namespace {

constexpr const char* kFormat = "recolab-robot";
constexpr int kVersion = 1;

std::uint64_t getId(const JsonCursor& c) {
  if (c.value().is_number_unsigned()) return c.value().get<std::uint64_t>();
  const long long v = c.getInt();
  if (v < 0) c.fail("must not be negative, got " + std::to_string(v));
  return static_cast<std::uint64_t>(v);
}

}  // namespace

Json provenanceToJson(const Provenance& p) {
  return {{"id", p.id},
          {"parents", p.parents},
          {"generation", p.generation},
          {"operators", p.operators},
          {"origin", p.origin}};
}

Provenance provenanceFromJson(const JsonCursor& c) {
  c.requireObject();
  Provenance p;
  if (auto id = c.optional("id")) p.id = getId(*id);
  if (auto ps = c.optional("parents")) {
    ps->requireArray();
    for (std::size_t i = 0; i < ps->size(); ++i) p.parents.push_back(getId(ps->at(i)));
  }
  p.generation = static_cast<int>(c.getIntIn("generation", 0, 0, 1'000'000'000));
  if (auto os = c.optional("operators")) {
    os->requireArray();
    for (std::size_t i = 0; i < os->size(); ++i) p.operators.push_back(os->at(i).getString());
  }
  p.origin = c.getString("origin", "");
  return p;
}

Robot randomRobot(Rng& rng, const RandomRobotConfig& config) {
  Robot r;
  r.name = "random";
  r.body = body::randomBody(rng, config.minParts, config.maxParts, config.constraints, {}, config.bodyModel);
  r.brain = brain::randomBrain(config.brain, r.body, rng, config.brainConfig);
  r.provenance.origin = "random";
  return r;
}

std::optional<std::string> checkRobot(const Robot& robot, const body::BodyConstraints& constraints) {
  if (auto r = body::checkBody(robot.body, constraints)) return "body: " + *r;
  if (auto r = brain::checkBrainMatchesBody(robot.brain, robot.body)) return "brain: " + *r;
  return std::nullopt;
}

Json toJson(const Robot& robot) {
  return {{"format", kFormat},
          {"version", kVersion},
          {"name", robot.name},
          {"body", body::toJson(robot.body)},
          {"brain", brain::toJson(robot.brain)},
          {"provenance", provenanceToJson(robot.provenance)}};
}

Robot robotFromJson(const JsonCursor& cursor) {
  cursor.requireObject();
  if (auto f = cursor.optional("format")) {
    if (f->getString() != kFormat)
      f->fail("expected \"" + std::string(kFormat) + "\", got \"" + f->getString() + "\"");
  }
  if (auto v = cursor.optional("version")) {
    if (v->getInt() != kVersion)
      v->fail("unsupported version " + std::to_string(v->getInt()) + " (this build reads 1)");
  }
  Robot r;
  (void)cursor.has("description");  // free text, ignored
  r.name = cursor.getString("name", "robot");
  r.body = body::bodyFromJson(cursor["body"]);
  if (auto b = cursor.optional("brain")) {
    r.brain = brain::brainFromJson(*b);
  } else {
    // A body-only file gets a brain with all-zero weights: valid, and recognisably untrained.
    Rng rng(1);
    r.brain = brain::randomBrain(brain::BrainKind::Recurrent, r.body, rng, {});
    for (auto& k : r.brain.connections) k.weight = 0.0;
  }
  if (auto p = cursor.optional("provenance")) r.provenance = provenanceFromJson(*p);
  return r;
}

bool isRobogenJson(const Json& j) {
  return j.is_object() && j.contains("body") && j["body"].is_object() && j["body"].contains("part");
}

Robot loadRobot(const std::filesystem::path& file) {
  if (isRobogenTextFile(file)) return loadRobogenTextRobot(file);  // RoboGen's older text format
  const Json j = readJsonFile(file);
  requireFileKind(j, file.string(), "robot");
  if (!isRobogenJson(j))
    return decodeDocument(j, file.string(), [](const JsonCursor& c) { return robotFromJson(c); });
  Robot r = decodeDocument(j, file.string(), [](const JsonCursor& c) { return robotFromRobogenJson(c); });
  // A plain RoboGen file carries no name: use the file's stem ("spider" for spider.robogen.json).
  if (!j.contains("recolab")) {
    r.name = file.stem().string();
    const std::string suffix = ".robogen";
    if (r.name.size() > suffix.size() && r.name.ends_with(suffix))
      r.name.resize(r.name.size() - suffix.size());
  }
  return r;
}

void saveRobot(const std::filesystem::path& file, const Robot& robot) {
  writeJsonFile(file, toJson(robot));
}

void saveRobogenRobot(const std::filesystem::path& file, const Robot& robot) {
  writeJsonFile(file, toRobogenJson(robot));
}

}  // namespace recolab::robot
