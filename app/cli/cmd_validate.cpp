// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli validate: recognises each file's kind (robot, RoboGen robot, arena, experiment, simulation
// settings, run database), checks it as that kind and prints "FILE: ok (KIND ...)" or "FILE: reason".

#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/common/json.hpp"
#include "recolab/evolution/experiment.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/robot/robogen_text.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {
namespace {

// A message that starts with the file name already says where; otherwise prefix it.
std::string located(const std::string& file, const std::string& what) {
  return what.rfind(file + ":", 0) == 0 ? what : file + ": " + what;
}

bool isSqliteFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char header[16] = {};
  in.read(header, sizeof header);
  return in.gcount() == 16 && std::string(header, 16) == std::string("SQLite format 3\0", 16);
}

// Checks one file; returns the "ok (...)" description or throws Error; `bad` is set for a robot that
// loads but breaks the constraints (the reason is returned).
std::string check(const std::string& file, const body::BodyConstraints& limits, bool& bad,
                  std::string& kindOut) {
  auto robotLine = [&](const robot::Robot& r, const std::string& kind) {
    if (auto why = robot::checkRobot(r, limits)) {
      bad = true;
      return *why;
    }
    const body::BodyStats s = body::stats(r.body);
    return "ok (" + kind + " '" + r.name + "', " + std::to_string(s.parts) + " parts, " +
           std::to_string(s.motors) + " motors, " + std::to_string(s.sensors) + " sensors, " +
           brain::kindName(r.brain.kind) + " brain)";
  };
  if (isSqliteFile(file)) {
    kindOut = "run database";
    const evolution::RunStore store = evolution::RunStore::open(file, /*readOnly=*/true);
    const evolution::Experiment e = store.experiment();
    const evolution::RunState st = store.state();
    const std::size_t robots = store.allRobots().size();
    return "ok (run database of experiment '" + e.name + "', " + std::to_string(st.generation + 1) + " of " +
           std::to_string(e.ea.generations + 1) + " generations stored, " + std::to_string(robots) +
           " robots)";
  }
  if (robot::isRobogenTextFile(file)) {
    kindOut = "RoboGen text robot";
    return robotLine(robot::loadRobot(file), kindOut);
  }
  const Json j = readJsonFile(file);
  const std::string kind = jsonFileKind(j);
  kindOut = kind;
  if (kind == "robot" || kind == "RoboGen robot") return robotLine(robot::loadRobot(file), kind);
  if (kind == "arena") {
    const arena::Arena a = arena::loadArena(file);
    return "ok (arena '" + a.name + "', " + std::to_string(a.obstacles.size()) + " obstacles, " +
           std::to_string(a.goals.size()) + " goals)";
  }
  if (kind == "experiment") {
    evolution::Experiment e = evolution::loadExperiment(file);
    e.name = file;  // validateExperiment names the experiment in its errors: here the file says where
    evolution::validateExperiment(e);
    return "ok (experiment, mu " + std::to_string(e.ea.mu) + ", lambda " + std::to_string(e.ea.lambda) +
           ", " + std::to_string(e.ea.generations) + " generations, fitness '" + e.fitness.name + "')";
  }
  if (kind == "simulation settings") {
    const sim::SimConfig s =
        decodeDocument(j, file, [](const JsonCursor& c) { return sim::simConfigFromJson(c); });
    return "ok (simulation settings, " + std::string(sim::engineName(s.engine)) + " engine, " +
           std::to_string(s.controlSteps()) + " control steps)";
  }
  throw Error(file +
              ": not a kind of file ReCoLab reads (a robot, RoboGen robot, arena, experiment, simulation "
              "settings or run database)");
}

int runValidate(Args& args) {
  const long long maxParts = args.integerIn("--max-parts", 0, 1'000'000).value_or(0);
  const bool quiet = args.flag("--quiet", "-q");
  const bool json = args.flag("--json");
  const std::vector<std::string> files = args.positionals();
  args.finish();
  if (files.empty()) throw UsageError("no files given");
  body::BodyConstraints limits;
  limits.maxParts = static_cast<int>(maxParts);
  int bad = 0;
  Json report = Json::array();
  for (const std::string& file : files) {
    std::string kind;
    if (json) {
      Json entry{{"file", file}};
      try {
        bool invalid = false;
        const std::string line = check(file, limits, invalid, kind);
        entry["valid"] = !invalid;
        entry[invalid ? "reason" : "summary"] = line;
        bad += invalid ? 1 : 0;
      } catch (const Error& e) {
        entry["valid"] = false;
        entry["reason"] = located(file, e.what());
        ++bad;
      }
      entry["kind"] = kind.empty() ? Json(nullptr) : Json(kind);
      if (!quiet || !entry["valid"].get<bool>()) report.push_back(entry);
      continue;
    }
    try {
      bool invalid = false;
      const std::string line = check(file, limits, invalid, kind);
      if (invalid) {
        std::cout << file << ": " << line << "\n";
        ++bad;
      } else if (!quiet) {
        std::cout << file << ": " << line << "\n";
      }
    } catch (const Error& e) {
      std::cout << located(file, e.what()) << "\n";
      ++bad;
    }
  }
  if (json) std::cout << report.dump(2) << "\n";
  return bad == 0 ? 0 : 1;
}

const bool kValidateRegistered = registerCommand(
    {"validate", "check robot, arena, experiment and run-database files",
     "usage: recolab-cli validate [--max-parts N] [-q] [--json] [--lenient] FILE...\n\n"
     "Recognises what each file is and checks it as that: robots (ReCoLab JSON, RoboGen JSON or text) for\n"
     "structure, constraints (one core, at most 3 sensors and 8 motors, no intersecting parts) and a brain\n"
     "matching the body; arenas against the arena schema; experiments as `evolve` would (parameters, the\n"
     "goal, seed robots); simulation settings; run databases (opened read-only). Prints \"FILE: ok (KIND "
     "...)\"\n"
     "or \"FILE: reason\" for every invalid file. Unknown keys are errors naming the nearest known key.\n"
     "Exit status 0 if all are valid, 1 otherwise.\n\n"
     "  --max-parts N  also require robots to have at most N parts (0 = no limit)\n"
     "  -q, --quiet    print only the problems\n"
     "  --json         one JSON array: per file its name, kind (null if not recognised), valid, and the\n"
     "                 summary or the reason\n"
     "  --lenient      unknown keys are warnings (stderr) instead of errors\n",
     runValidate});

}  // namespace
}  // namespace recolab::cli
