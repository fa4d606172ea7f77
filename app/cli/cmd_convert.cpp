// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli convert: robot files between ReCoLab's format and RoboGen's.

#include <iostream>

#include "cli.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {
namespace {

int runConvert(Args& args) {
  const auto out = args.option("--output", "-o");
  const std::string to = args.string("--to", "recolab");
  const std::vector<std::string> in = args.positionals();
  args.finish();
  if (in.size() != 1) throw UsageError("expected exactly one input file");
  if (!out) throw UsageError("-o FILE is required");
  if (to != "recolab" && to != "robogen")
    throw UsageError("--to: expected recolab or robogen, got '" + to + "'");
  const robot::Robot r = robot::loadRobot(in.front());
  if (to == "robogen") {
    robot::saveRobogenRobot(*out, r);
  } else {
    robot::saveRobot(*out, r);
  }
  return 0;
}

const bool kConvertRegistered = registerCommand(
    {"convert", "convert a robot between ReCoLab and RoboGen JSON",
     "usage: recolab-cli convert IN.json -o OUT.json [--to recolab|robogen]\n\n"
     "Reads a robot in either format (detected from its content) and writes it in the requested one\n"
     "(default recolab). ReCoLab-only data (name, brain kind, provenance) is kept in an extra \"recolab\"\n"
     "object of the RoboGen file, so converting there and back gives the same file.\n\n"
     "  --to FORMAT       recolab or robogen\n"
     "  -o, --output FILE where to write\n",
     runConvert});

}  // namespace
}  // namespace recolab::cli
