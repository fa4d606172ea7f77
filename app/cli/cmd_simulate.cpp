// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli simulate: one evaluation of a robot file in an arena; final pose, distance, validity,
// optionally the trajectory as CSV.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "field_options.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {
namespace {

Json poseJson(const sim::CorePose& p) {
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"yaw", p.yaw}};
}

// The robot at t = 0 in the form of RoboGen's fidelity trace (P: part roots with their attitude as x y z w;
// J: every motor's hinge anchor and axis), so the two can be compared line by line.
void writeGeometry(const std::string& file, const robot::Robot& robot, const sim::Simulation& simulation) {
  const body::Assembly assembly = body::assemble(robot.body);
  std::vector<sim::LinkPose> links;
  simulation.linkPoses(links);
  std::ofstream out(file);
  if (!out) throw Error(file + ": cannot open for writing");
  char buf[256];
  const auto roots = sim::partRoots(assembly, links);
  std::size_t link = 0;
  int motor = 0;
  for (std::size_t i = 0; i < assembly.parts.size(); ++i) {
    const auto& p = assembly.parts[i];
    const sim::LinkPose& l = links.at(link);
    std::snprintf(buf, sizeof buf, "P %s %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", p.node->id.c_str(),
                  roots[i].x(), roots[i].y(), roots[i].z(), l.qx, l.qy, l.qz, l.qw);
    out << buf;
    if (body::isMotor(p.node->type)) {
      const Eigen::Quaterniond q(l.qw, l.qx, l.qy, l.qz);
      const Eigen::Vector3d anchor = Eigen::Vector3d(l.px, l.py, l.pz) + q * p.geometry.jointPivot;
      const Eigen::Vector3d axis = q * p.geometry.jointAxis;
      std::snprintf(buf, sizeof buf, "J %d %s %.6f %.6f %.6f %.6f %.6f %.6f\n", motor++, p.node->id.c_str(),
                    anchor.x(), anchor.y(), anchor.z(), axis.x(), axis.y(), axis.z());
      out << buf;
    }
    link += p.geometry.links.size();
  }
  if (!out) throw Error(file + ": write failed");
}

void writeTrajectory(const std::string& file, const sim::Recording& rec, int inputs, int outputs) {
  std::ofstream out(file);
  if (!out) throw Error(file + ": cannot open for writing");
  out << "t,x,y,z,yaw";
  for (int i = 0; i < outputs; ++i) out << ",a" << i;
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
    for (double v : s.joints) put(v);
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
  const auto geometry = args.option("--geometry");
  const bool json = args.flag("--json");
  const sim::Engine engine = engineOption(args);
  const long long iterations = fieldInteger(args, "--iterations", "/sim/solverIterations");
  const std::string solverName =
      args.string("--joint-solver", std::string(sim::jointSolverName(sim::SimConfig{}.jointSolver)));
  const std::string irHits = fieldChoice(args, "--ir-hits", "/sim/irHits");
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one robot file");
  if (const std::string why =
          ValueRange{0.0, sim::kMaxSeconds, true}.problem(seconds, false, "simulated seconds");
      !why.empty())
    throw UsageError("--seconds: " + why);
  if (seed < 0) throw UsageError("--seed: must not be negative, got " + std::to_string(seed));
  const std::optional<sim::JointSolver> solver = sim::jointSolverFromName(solverName);
  if (!solver)
    throw UsageError("--joint-solver: must be " + wordList(sim::kJointSolverWords) + ", got '" + solverName +
                     "'");

  const robot::Robot robot = robot::loadRobot(pos[0]);
  const auto arenaFile = resolveData(arenaName, "arenas", ".json");
  const arena::Arena arena = arena::loadArena(arenaFile);
  sim::SimConfig config;
  config.seconds = seconds;
  config.engine = engine;
  config.solverIterations = static_cast<int>(iterations);
  config.jointSolver = *solver;
  // The word (one of the parameter table's choices) read as the experiment file's sim.irHits is, by the
  // JSON form's own reading: the one mapping of the words to sim::IrHits.
  const Json irHitsField{{"irHits", irHits}};
  config.irHits = sim::simConfigFromJson(JsonCursor(irHitsField, "--ir-hits")).irHits;
  if (auto why = sim::timeProblem(config)) throw UsageError("--" + why->first + ": " + why->second);
  if (geometry) {
    // The robot as placed, before any physics step.
    sim::SimConfig still = config;
    still.holdSteps = 0;
    writeGeometry(*geometry, robot, sim::Simulation(robot, arena, still));
  }
  sim::Simulation simulation(robot, arena, config);
  sim::EvaluateOptions options;
  options.seed = static_cast<std::uint64_t>(seed);
  options.recordSamples = true;
  sim::EvaluationOutcome o = sim::runEpisode(simulation, robot.brain, options);
  if (o.valid) {
    if (auto outside = arena::outsideWalls(arena, o.end.x, o.end.y)) {
      o.valid = false;
      o.invalidReason = *outside;
    }
  }
  std::vector<sim::LinkPose> finalLinks;
  simulation.linkPoses(finalLinks);
  const double racingFitness =
      sim::racingDistance(sim::partRoots(body::assemble(robot.body), finalLinks), o.start);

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
           {"racing", racingFitness},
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
  std::printf("racing (RoboGen's fitness, nearest part to the start): %.4f m\n", racingFitness);
  std::printf("valid: %s\n", o.valid ? "yes" : ("no: " + o.invalidReason).c_str());
  if (trajectory) std::printf("trajectory: %s (%zu rows)\n", trajectory->c_str(), o.recording.samples.size());
  return 0;
}

// The --ir-hits line comes from the parameter table (field_options.hpp), complete only once every static
// initialiser has run: the help is built when first asked for.
std::string simulateUsage() {
  return "usage: recolab-cli simulate ROBOT.json [--arena ARENA] [--seconds S] [--seed N] [--trajectory "
         "FILE.csv] [--geometry FILE] [--iterations N] [--joint-solver S] [--ir-hits H] [--engine E] "
         "[--json]\n\n"
         "Loads ROBOT.json (ReCoLab or RoboGen format), places it at the arena's start pose resting on the "
         "floor,\n"
         "runs its brain for S simulated seconds (default 8) and prints the final core position, the "
         "distance\n"
         "from the start (the chapter 3 fitness), RoboGen's racing fitness (the smallest distance of any "
         "part's\n"
         "root from the start) and whether the simulation stayed valid.\n\n"
         "  --arena ARENA        a shipped arena name (open, thesis-obstacles, maze) or a JSON file; default "
         "open\n"
         "  --seconds S          evaluation length in simulated seconds, up to 3600 (default 8)\n"
         "  --seed N             seed of the sensor/motor noise stream (default 1)\n"
         "  --trajectory FILE    write one CSV row per control step: t,x,y,z,yaw,a0..,in0..,out0.. (a: "
         "motor\n"
         "                       hinge angles, rad)\n"
         "  --geometry FILE      write the robot at t = 0 as RoboGen's fidelity trace does: P lines (every "
         "part's\n"
         "                       root position and attitude x y z w), J lines (every motor's hinge anchor "
         "and "
         "axis)\n" +
         fieldHelp("--iterations", "N", "/sim/solverIterations", 23) +
         "  --joint-solver S     the recolab engine's solver: articulated, direct (physics revision 5) or "
         "sweeps\n"
         "                       (revision 4); default the simulator's\n" +
         fieldHelp("--ir-hits", "H", "/sim/irHits", 23) +
         "  --json               print one JSON object instead of text\n" + std::string(kEngineHelp);
}

const bool kSimulateRegistered = registerCommand(
    {"simulate", "simulate one robot in an arena and report where it went", "", runSimulate, simulateUsage});

}  // namespace
}  // namespace recolab::cli
