// recolab-cli simulate: one evaluation of a robot file in an arena; final pose, distance, validity,
// optionally the trajectory as CSV.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {
namespace {

Json poseJson(const sim::CorePose& p) {
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"yaw", p.yaw}};
}

void writeTrajectory(const std::string& file, const sim::Recording& rec, int inputs, int outputs) {
  std::ofstream out(file);
  if (!out) throw Error(file + ": cannot open for writing");
  out << "t,x,y,z,yaw";
  for (int i = 0; i < inputs; ++i) out << ",in" << i;
  for (int i = 0; i < outputs; ++i) out << ",out" << i;
  out << "\n";
  char buf[32];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    out << buf;
  };
  for (const auto& s : rec.samples) {
    std::snprintf(buf, sizeof buf, "%.6f", s.t);
    out << buf;
    put(s.core.x);
    put(s.core.y);
    put(s.core.z);
    put(s.core.yaw);
    for (double v : s.inputs) put(v);
    for (double v : s.outputs) put(v);
    out << "\n";
  }
  if (!out) throw Error(file + ": write failed");
}

int runSimulate(Args& args) {
  const std::string arenaName = args.string("--arena", "open");
  const double seconds = args.number("--seconds", 8.0);
  const long long seed = args.integer("--seed", 1);
  const auto trajectory = args.option("--trajectory");
  const bool json = args.flag("--json");
  const sim::Engine engine = engineOption(args);
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one robot file");
  if (!(seconds > 0)) throw UsageError("--seconds: must be positive");
  if (seed < 0) throw UsageError("--seed: must not be negative");

  const robot::Robot robot = robot::loadRobot(pos[0]);
  const auto arenaFile = resolveData(arenaName, "arenas", ".json");
  const arena::Arena arena = arena::loadArena(arenaFile);
  sim::SimConfig config;
  config.seconds = seconds;
  config.engine = engine;
  sim::Simulation simulation(robot, arena, config);
  sim::EvaluateOptions options;
  options.seed = static_cast<std::uint64_t>(seed);
  options.recordSamples = true;
  const sim::EvaluationOutcome o = sim::runEpisode(simulation, robot.brain, options);

  const double distance = std::hypot(o.end.x - o.start.x, o.end.y - o.start.y);
  double path = 0.0;
  double px = o.start.x, py = o.start.y;
  for (const auto& s : o.recording.samples) {
    path += std::hypot(s.core.x - px, s.core.y - py);
    px = s.core.x;
    py = s.core.y;
  }
  if (trajectory) writeTrajectory(*trajectory, o.recording, simulation.inputCount(), simulation.motorCount());

  if (json) {
    Json j{{"robot", pos[0]},
           {"arena", arena.name},
           {"seconds", o.seconds},
           {"seed", seed},
           {"valid", o.valid},
           {"start", poseJson(o.start)},
           {"end", poseJson(o.end)},
           {"distance", distance},
           {"pathLength", path},
           {"bodies", simulation.bodyCount()},
           {"motors", simulation.motorCount()},
           {"inputs", simulation.inputCount()}};
    if (!o.valid) j["invalidReason"] = o.invalidReason;
    if (trajectory) j["trajectory"] = *trajectory;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("robot %s in arena %s, %.3f s simulated (seed %lld)\n", robot.name.c_str(), arena.name.c_str(),
              o.seconds, seed);
  std::printf("final core position: x=%.4f y=%.4f z=%.4f m, yaw=%.2f deg\n", o.end.x, o.end.y, o.end.z,
              o.end.yaw * 180.0 / M_PI);
  std::printf("distance from start: %.4f m (path length %.4f m)\n", distance, path);
  std::printf("valid: %s\n", o.valid ? "yes" : ("no: " + o.invalidReason).c_str());
  if (trajectory) std::printf("trajectory: %s (%zu rows)\n", trajectory->c_str(), o.recording.samples.size());
  return 0;
}

const bool registered = registerCommand(
    {"simulate", "simulate one robot in an arena and report where it went",
     "usage: recolab-cli simulate ROBOT.json [--arena ARENA] [--seconds S] [--seed N] [--trajectory "
     "FILE.csv] [--engine E] [--json]\n\n"
     "Loads ROBOT.json (ReCoLab or RoboGen format), places it at the arena's start pose resting on the "
     "floor,\n"
     "runs its brain for S simulated seconds (default 8) and prints the final core position, the distance\n"
     "from the start (the chapter 3 fitness) and whether the simulation stayed valid.\n\n"
     "  --arena ARENA        a shipped arena name (open, thesis-obstacles, maze) or a JSON file; default "
     "open\n"
     "  --seconds S          evaluation length in simulated seconds (default 8)\n"
     "  --seed N             seed of the sensor/motor noise stream (default 1)\n"
     "  --trajectory FILE    write one CSV row per control step: t,x,y,z,yaw,in0..,out0..\n"
     "  --json               print one JSON object instead of text\n" +
         std::string(kEngineHelp),
     runSimulate});

}  // namespace
}  // namespace recolab::cli
