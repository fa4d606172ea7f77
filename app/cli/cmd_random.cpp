// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli random: writes a valid random robot (same seed, same file).

#include <iostream>

#include "cli.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {
namespace {

int runRandom(Args& args) {
  const long long seed = args.integer("--seed", 1);
  const auto parts = parseRange("--parts", args.string("--parts", "2:10"));
  const std::string brainName = args.string("--brain", "recurrent");
  const long long maxParts = args.integerIn("--max-parts", 0, 1'000'000).value_or(0);
  const std::string format = args.string("--format", "recolab");
  const auto out = args.option("--output", "-o");
  const bool quiet = args.flag("--quiet", "-q");
  args.finish();
  if (!out) throw UsageError("-o FILE is required");
  if (seed < 0) throw UsageError("--seed: must not be negative, got " + std::to_string(seed));
  if (parts.first < 1) throw UsageError("--parts: MIN must be at least 1 (the core)");
  auto kind = brain::brainKindFromName(brainName);
  if (!kind) throw UsageError("--brain: expected recurrent or ffn, got '" + brainName + "'");
  if (format != "recolab" && format != "robogen") throw UsageError("--format: expected recolab or robogen");

  robot::RandomRobotConfig cfg;
  cfg.minParts = parts.first;
  cfg.maxParts = parts.second;
  cfg.brain = *kind;
  cfg.constraints.maxParts = static_cast<int>(maxParts);
  Rng rng(deriveSeed(static_cast<std::uint64_t>(seed), 0, Purpose::RandomRobot));
  robot::Robot r = robot::randomRobot(rng, cfg);
  r.name = "random-" + std::to_string(seed);
  if (format == "robogen") {
    robot::saveRobogenRobot(*out, r);
  } else {
    robot::saveRobot(*out, r);
  }
  if (!quiet) {
    const body::BodyStats s = body::stats(r.body);
    std::cout << *out << ": " << s.parts << " parts (" << s.motors << " motors, " << s.sensors
              << " sensors), " << brain::kindName(r.brain.kind) << " brain with " << r.brain.neurons.size()
              << " neurons\n";
  }
  return 0;
}

const bool kRandomRegistered = registerCommand(
    {"random", "write a random valid robot",
     "usage: recolab-cli random --seed S [--parts MIN:MAX] [--brain recurrent|ffn] [--max-parts N]\n"
     "                          [--format recolab|robogen] -o robot.json\n\n"
     "Writes a random robot whose body satisfies every constraint (one core, at most 3 sensors and 8\n"
     "motors, no intersecting parts) and whose brain matches the body. The same seed gives the same file.\n\n"
     "  --seed S          run seed (default 1)\n"
     "  --parts MIN:MAX   part count, core included, drawn uniformly (default 2:10)\n"
     "  --brain KIND      recurrent (RoboGen) or ffn (ReCoAl feed-forward); default recurrent\n"
     "  --max-parts N     hard part limit (0 = none)\n"
     "  --format F        recolab (default) or robogen JSON\n"
     "  -o, --output FILE where to write\n"
     "  -q, --quiet       print nothing\n",
     runRandom});

}  // namespace
}  // namespace recolab::cli
