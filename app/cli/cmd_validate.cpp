// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli validate: checks robot and arena files; prints "FILE: reason" for each bad one.

#include <iostream>

#include "cli.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {
namespace {

// Arena files have "size" or "obstacles"/"goals" and no "body".
bool looksLikeArena(const Json& j) {
  return j.is_object() && !j.contains("body") &&
         (j.contains("size") || j.contains("obstacles") || j.contains("goals"));
}

// A message that starts with the file name already says where; otherwise prefix it.
std::string located(const std::string& file, const std::string& what) {
  return what.rfind(file + ":", 0) == 0 ? what : file + ": " + what;
}

int runValidate(Args& args) {
  const long long maxParts = args.integer("--max-parts", 0);
  const bool quiet = args.flag("--quiet", "-q");
  const std::vector<std::string> files = args.positionals();
  args.finish();
  if (files.empty()) throw UsageError("no files given");
  body::BodyConstraints limits;
  limits.maxParts = static_cast<int>(maxParts);
  int bad = 0;
  for (const std::string& file : files) {
    try {
      const Json j = readJsonFile(file);
      if (looksLikeArena(j)) {
        const arena::Arena a = arena::loadArena(file);
        if (!quiet)
          std::cout << file << ": ok (arena '" << a.name << "', " << a.obstacles.size() << " obstacles, "
                    << a.goals.size() << " goals)\n";
        continue;
      }
      const robot::Robot r = robot::loadRobot(file);
      if (auto why = robot::checkRobot(r, limits)) {
        std::cout << file << ": " << *why << "\n";
        ++bad;
        continue;
      }
      if (!quiet) {
        const body::BodyStats s = body::stats(r.body);
        std::cout << file << ": ok (robot '" << r.name << "', " << s.parts << " parts, " << s.motors
                  << " motors, " << s.sensors << " sensors, " << brain::kindName(r.brain.kind) << " brain)\n";
      }
    } catch (const Error& e) {
      std::cout << located(file, e.what()) << "\n";
      ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}

const bool registered = registerCommand(
    {"validate", "check robot and arena files",
     "usage: recolab-cli validate [--max-parts N] [-q] FILE...\n\n"
     "Checks each file: robots (ReCoLab or RoboGen JSON) for structure, constraints (one core, at most 3\n"
     "sensors and 8 motors, no intersecting parts) and a brain matching the body; arenas (files with\n"
     "\"size\", \"obstacles\" or \"goals\" and no \"body\") against the arena schema. Prints \"FILE: "
     "reason\"\n"
     "for every invalid file. Exit status 0 if all are valid, 1 otherwise.\n\n"
     "  --max-parts N  also require at most N parts (0 = no limit)\n"
     "  -q, --quiet    print only the problems\n",
     runValidate});

}  // namespace
}  // namespace recolab::cli
