// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli bench: a dispatcher over registered benchmarks, and `bench sim`, the simulator's throughput.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>

#include "bench.hpp"
#include "bench_reference.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {

namespace {

Registry<Benchmark>& benchmarkRegistry() {
  static Registry<Benchmark> r("benchmark", {}, RegistryOrder::ByName);
  return r;
}

// ---- bench sim -------------------------------------------------------------------------------------------

// RoboGen (ODE) on a 17-part walker, the yardstick: physics steps per second on one core.
constexpr double kRobogenStepsPerSecond = 20000.0;
// Part counts of the generated reference robots, and their fixed seeds (so every machine benches the same).
constexpr int kReferenceParts[] = {1, 5, 10, 15};
// Resets timed per case for the reset cost.
constexpr int kResetRepeats = 2000;

// Seeds tried per part count until the random robot has at least this share of hinges among its parts, so
// the reference robots exercise the joint solver rather than being rigid lumps.
constexpr int kMotorShareDivisor = 4;
constexpr int kMaxSeedTries = 1000;

struct Case {
  std::string robot;
  int parts = 0;
  robot::Robot r;
};

// The generated reference robot of `parts` parts: the first of its fixed seeds with enough hinges.
robot::Robot referenceRobot(int parts) {
  robot::RandomRobotConfig cfg;
  cfg.minParts = cfg.maxParts = parts;
  cfg.constraints.maxParts = parts;
  robot::Robot r;
  for (int extra = 0; extra < kMaxSeedTries; ++extra) {
    Rng rng(deriveSeed(kReferenceSeed, static_cast<std::uint64_t>(parts), Purpose::RandomRobot,
                       static_cast<std::uint64_t>(extra)));
    r = robot::randomRobot(rng, cfg);
    if (body::stats(r.body).motors >= parts / kMotorShareDivisor) break;
  }
  return r;
}

// One evaluation of `seconds` on `s`: its outcome and the physics steps per second of this thread's CPU.
struct Timed {
  sim::EvaluationOutcome outcome;
  double stepsPerSecond = 0, cpuSeconds = 0;
};
Timed timedEpisode(sim::Simulation& s, const brain::BrainGenome& brain, double seconds) {
  sim::EvaluateOptions opt;
  opt.seconds = seconds;
  const std::uint64_t before = s.physicsSteps();
  const double t0 = threadCpuSeconds();
  Timed t;
  t.outcome = sim::runEpisode(s, brain, opt);
  t.cpuSeconds = threadCpuSeconds() - t0;
  t.stepsPerSecond = static_cast<double>(s.physicsSteps() - before) / t.cpuSeconds;
  return t;
}

std::vector<Case> referenceRobots() {
  std::vector<Case> cases;
  for (int parts : kReferenceParts) {
    Case c;
    c.r = referenceRobot(parts);
    c.parts = body::stats(c.r.body).parts;
    c.robot = "random-" + std::to_string(parts);
    cases.push_back(std::move(c));
  }
  // The thesis-style walker, if the examples ship it.
  try {
    const auto file = dataFile("examples/walker17.json");
    Case c;
    c.r = robot::loadRobot(file);
    c.parts = body::stats(c.r.body).parts;
    c.robot = "walker17";
    cases.push_back(std::move(c));
  } catch (const Error&) {
    // not shipped (yet): the generated robots still cover 1..15 parts
  }
  return cases;
}

struct Result {
  std::string robot, arena;
  int parts = 0, bodies = 0, motors = 0;
  double stepsPerSecond = 0, realTime = 0, resetMicros = 0, buildMicros = 0, travelled = 0;
  bool valid = true;
};

Result measure(const Case& c, const std::string& arenaName, const arena::Arena& arena, double seconds,
               int iterations, sim::Engine engine) {
  Result r;
  r.robot = c.robot;
  r.arena = arenaName;
  r.parts = c.parts;
  sim::SimConfig config;
  config.solverIterations = iterations;
  config.engine = engine;
  const double t0 = threadCpuSeconds();
  sim::Simulation s(c.r, arena, config);
  r.buildMicros = (threadCpuSeconds() - t0) * 1e6;
  r.bodies = s.bodyCount();
  r.motors = s.motorCount();
  const Timed t = timedEpisode(s, c.r.brain, seconds);
  const sim::EvaluationOutcome& o = t.outcome;
  r.stepsPerSecond = t.stepsPerSecond;
  r.realTime = o.seconds / t.cpuSeconds;
  r.valid = o.valid;
  r.travelled = std::hypot(o.end.x - o.start.x, o.end.y - o.start.y);
  const double t2 = threadCpuSeconds();
  for (int i = 0; i < kResetRepeats; ++i) s.reset(static_cast<std::uint64_t>(i));
  r.resetMicros = (threadCpuSeconds() - t2) * 1e6 / kResetRepeats;
  return r;
}

const NumberOption kSimSeconds{.flag = "--seconds",
                               .metavar = "S",
                               .meaning = "Simulated time of each case's evaluation",
                               .unit = "s",
                               .range = sim::ranges::kSeconds,
                               .fallback = 20.0};

int runSimBench(Args& args) {
  const bool json = args.flag("--json");
  const double seconds = kSimSeconds.read(args);
  const long long iterations = solverIterationsOption().readInteger(args);
  const sim::Engine engine = engineOption(args);
  finishBench(args);

  std::vector<Result> results;
  const std::vector<Case> cases = referenceRobots();
  for (const std::string name : {"open", "thesis-obstacles"}) {
    const arena::Arena arena = arena::loadArena(resolveData(name, "arenas", ".json"));
    for (const auto& c : cases)
      results.push_back(measure(c, name, arena, seconds, static_cast<int>(iterations), engine));
  }

  if (json) {
    Json out = Json::array();
    for (const auto& r : results) {
      out.push_back({{"robot", r.robot},
                     {"arena", r.arena},
                     {"parts", r.parts},
                     {"bodies", r.bodies},
                     {"motors", r.motors},
                     {"stepsPerSecond", r.stepsPerSecond},
                     {"realTimeFactor", r.realTime},
                     {"resetMicroseconds", r.resetMicros},
                     {"buildMicroseconds", r.buildMicros},
                     {"vsRobogen", r.stepsPerSecond / kRobogenStepsPerSecond},
                     {"valid", r.valid},
                     {"travelled", r.travelled}});
    }
    const Json doc{{"benchmark", "sim"},
                   {"seconds", seconds},
                   {"solverIterations", iterations},
                   {"engine", sim::engineName(engine)},
                   {"threads", 1},
                   {"results", out}};
    std::cout << doc.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "bench sim: %.0f simulated s per case, engine %s, %lld solver iterations, one thread, CPU time; "
      "yardstick RoboGen/ODE %.0f steps/s (17 parts)\n\n",
      seconds, std::string(sim::engineName(engine)).c_str(), iterations, kRobogenStepsPerSecond);
  std::printf("%-18s %-11s %5s %6s %6s %12s %10s %9s %9s %8s\n", "arena", "robot", "parts", "bodies",
              "motors", "steps/s", "x realtime", "reset us", "build us", "vs ODE");
  for (const auto& r : results) {
    std::printf("%-18s %-11s %5d %6d %6d %12.0f %10.1f %9.2f %9.1f %7.1fx%s\n", r.arena.c_str(),
                r.robot.c_str(), r.parts, r.bodies, r.motors, r.stepsPerSecond, r.realTime, r.resetMicros,
                r.buildMicros, r.stepsPerSecond / kRobogenStepsPerSecond, r.valid ? "" : "  (diverged)");
  }
  return 0;
}

// ---- bench scaling ---------------------------------------------------------------------------------------

// Part counts of the scaling robots: 2 to 30.
constexpr int kScalingMinParts = 2, kScalingMaxParts = 30, kScalingStride = 2;

const NumberOption kScalingSeconds{.flag = "--seconds",
                                   .metavar = "S",
                                   .meaning = "Simulated time of each robot's evaluation",
                                   .unit = "s",
                                   .range = sim::ranges::kSeconds,
                                   .fallback = 10.0};
const NumberOption kScalingRepeats{
    .flag = "--repeats",
    .metavar = "N",
    .meaning = "Sweeps over all the robots; each figure is the fastest of its N evaluations",
    .range = ValueRange{1, 100},
    .fallback = 3,
    .integer = true};

int runScalingBench(Args& args) {
  const bool json = args.flag("--json");
  const double seconds = kScalingSeconds.read(args);
  const long long repeats = kScalingRepeats.readInteger(args);
  const sim::Engine engine = engineOption(args);
  finishBench(args);
  const arena::Arena arena = arena::loadArena(resolveData("open", "arenas", ".json"));
  struct Row {
    int parts = 0, bodies = 0, motors = 0;
    double withSelf = 0, withoutSelf = 0;
    bool valid = true;
  };
  std::vector<Row> rows;
  std::vector<robot::Robot> robots;
  for (int parts = kScalingMinParts; parts <= kScalingMaxParts; parts += kScalingStride) {
    robots.push_back(referenceRobot(parts));
    rows.emplace_back().parts = body::stats(robots.back().body).parts;
  }
  // Each figure is the fastest of `repeats` evaluations, one in each of `repeats` sweeps over every robot:
  // on a shared machine another program's load only ever slows a run down, and it comes in bursts of
  // seconds, which then spoil one sweep rather than every repeat of one robot.
  for (long long k = 0; k < repeats; ++k) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Row& row = rows[i];
      for (const bool self : {true, false}) {
        sim::SimConfig config;
        config.engine = engine;
        config.selfCollision = self;
        sim::Simulation s(robots[i], arena, config);
        row.bodies = s.bodyCount();
        row.motors = s.motorCount();
        const Timed t = timedEpisode(s, robots[i].brain, seconds);
        double& best = self ? row.withSelf : row.withoutSelf;
        best = std::max(best, t.stepsPerSecond);
        row.valid = row.valid && t.outcome.valid;
      }
    }
  }
  if (json) {
    Json out = Json::array();
    for (const auto& r : rows)
      out.push_back({{"parts", r.parts},
                     {"bodies", r.bodies},
                     {"motors", r.motors},
                     {"stepsPerSecond", r.withSelf},
                     {"stepsPerSecondNoSelfCollision", r.withoutSelf},
                     {"valid", r.valid}});
    std::cout << Json{{"benchmark", "scaling"},
                      {"seconds", seconds},
                      {"repeats", repeats},
                      {"engine", sim::engineName(engine)},
                      {"physicsRevision", sim::kPhysicsRevision},
                      {"results", out}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf(
      "bench scaling: %.0f simulated s per robot, fastest of %lld, engine %s, open arena, one thread, CPU "
      "time\n\n",
      seconds, repeats, std::string(sim::engineName(engine)).c_str());
  std::printf("%5s %6s %6s %14s %14s %14s\n", "parts", "bodies", "motors", "steps/s", "no self-coll.",
              "us/step/part");
  for (const auto& r : rows)
    std::printf("%5d %6d %6d %14.0f %14.0f %14.3f%s\n", r.parts, r.bodies, r.motors, r.withSelf,
                r.withoutSelf, 1e6 / r.withSelf / r.parts, r.valid ? "" : "  (diverged)");
  return 0;
}

// The options that are not numbers, shared by the simulator's benchmarks.
const char* kEngineAndJson =
    "  --engine E       physics engine: recolab (ReCoLab's own, default) or bullet (the reference)\n"
    "  --json           print one JSON object instead of the table\n";

const bool kScalingRegistered = registerBenchmark(
    {"scaling", "simulator steps/s against the number of parts, with and without self-collision",
     benchUsage(
         "usage: recolab-cli bench scaling [--json] [--seconds S] [--repeats N] [--engine E]\n"
         "  Physics steps per second against the robot's size: one generated robot (fixed seeds, random\n"
         "  brain, at least a quarter of its parts hinges) of every even part count from 2 to 30,\n"
         "  evaluated for S simulated seconds on the open arena, with the robot's parts colliding with\n"
         "  each other (RoboGen's rule, the default) and without (sim.selfCollision false). One thread,\n"
         "  CPU time; each figure is the fastest of N sweeps over all the robots, which other programs'\n"
         "  load on a shared machine disturbs least. tools/plot-scaling.py draws the JSON form as\n"
         "  docs/scaling.svg.\n",
         {&kScalingSeconds, &kScalingRepeats}, kEngineAndJson),
     runScalingBench});

// ---- the dispatcher --------------------------------------------------------------------------------------

int runList() {
  for (const auto& b : benchmarkRegistry().entries()) std::cout << b.name << "\t" << b.summary << "\n";
  return 0;
}

int runBench(Args& args) {
  Args peek = args;  // a copy: find the target without consuming anything the benchmark will declare
  const std::vector<std::string> pos = peek.positionals();
  if (pos.empty()) throw UsageError("name a benchmark (recolab-cli bench list shows them)");
  const std::string& target = pos.front();
  if (target == "list") {
    finishBench(args);
    return runList();
  }
  const auto benchmark = benchmarkRegistry().find(target);
  if (!benchmark)
    throw UsageError("unknown benchmark '" + target + "' (known: " + benchmarkRegistry().known() +
                     "; the target comes first)");
  try {
    return benchmark->run(args);
  } catch (const UsageError& e) {
    // The target's own options, not every target's.
    throw UsageError(e.what(), e.usage().empty() ? benchmark->usage : e.usage());
  }
}

const std::string kSimUsage = benchUsage(
    "usage: recolab-cli bench sim [--json] [--seconds S] [--iterations N] [--engine E]\n"
    "  Physics steps per second and real-time factor of the simulator on one thread, for generated\n"
    "  reference robots of 1, 5, 10 and 15 parts (fixed seeds, random brains; plus examples/walker17.json\n"
    "  if shipped), on the 'open' and 'thesis-obstacles' arenas, with the cost of an episode reset and of\n"
    "  building the world. Each case runs one evaluation of S simulated seconds, brain and sensors\n"
    "  included. Times are the thread's CPU time, so a loaded machine does not distort them.\n",
    {&kSimSeconds, &solverIterationsOption()}, kEngineAndJson);

const bool kSimRegistered =
    registerBenchmark({"sim", "simulator steps/s, real-time factor, reset cost", kSimUsage, runSimBench});

const bool kBenchRegistered = registerCommand(
    {"bench", "performance benchmarks (bench list shows the targets)",
     "usage: recolab-cli bench TARGET [options]\n"
     "       recolab-cli bench list\n\n"
     "Runs one benchmark; the TARGET word comes first. Release builds only give meaningful "
     "numbers.\n\n" +
         kSimUsage +
         "\nOther areas add targets (e.g. 'evolve', 'learn'); 'bench list' shows what this build has.\n",
     runBench});

}  // namespace

// The column where an option's text starts: "  --iterations N   " (the longest flag and metavar).
constexpr int kBenchOptionColumn = 19;

std::string benchUsage(const std::string& head, std::initializer_list<const NumberOption*> options,
                       const std::string& tail) {
  std::string usage = head;
  for (const NumberOption* o : options) usage += o->help(kBenchOptionColumn);
  return usage + tail;
}

const NumberOption& solverIterationsOption() {
  // The range and default of the experiment's /sim/solverIterations, from their homes (sim::ranges and
  // SimConfig): the parameter table itself is complete only after every static initialiser.
  static const NumberOption option{
      .flag = "--iterations",
      .metavar = "N",
      .meaning = "Most constraint-solver sweeps per physics step, as /sim/solverIterations",
      .range = sim::ranges::kSolverIterations,
      .fallback = static_cast<double>(sim::SimConfig{}.solverIterations),
      .integer = true};
  return option;
}

bool registerBenchmark(Benchmark benchmark) {
  return benchmarkRegistry().add(std::move(benchmark));
}

const Registry<Benchmark>& benchmarks() {
  return benchmarkRegistry();
}

void finishBench(Args& args) {
  const std::vector<std::string> pos = args.positionals();
  if (pos.size() > 1) throw UsageError("unexpected argument '" + pos[1] + "'");
  args.finish();
}

}  // namespace recolab::cli
