// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-bench-mujoco: ReCoLab's own engine (recolab) against MuJoCo on the same robot, controller and
// arena. Builds the MJCF of the robot from ReCoLab's own physics model (mjcf.hpp), drives both engines with
// the robot's brain at the same actuation rate (MuJoCo's sensors emulated from its body state as ReCoLab
// computes them, mujoco_robot.hpp), checks that the two trajectories agree over the first second, and times
// both for the same simulated time, alternating the engines in one process. See README.md.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "bench_reference.hpp"
#include "mjcf.hpp"
#include "mujoco_robot.hpp"
#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "sim/robot_model.hpp"

namespace recolab::bench {
namespace {

// Agreement over the first second (README.md, "Tolerance"): RMS over the control steps of the core's
// position difference at most 10 mm plus 10 % of the distance ReCoLab's core travels in that time, and RMS
// of the hinge-angle difference over every servo at most 10 degrees.
constexpr double kComparePositionFloor = 0.010;  // m
constexpr double kComparePositionShare = 0.10;
constexpr double kCompareAngleTolerance = 10.0;  // degrees
// The servos' rotor inertia (MjcfOptions::armature), kg·m²: what lets a velocity actuator hold a servo's
// stiffness at 5 ms with explicit Euler (README.md, "Servo").
constexpr double kDefaultArmature = 2e-4;

// ---- The comparison and the timing ----------------------------------------------------------------------

struct Case {
  std::string name;
  robot::Robot robot;
  arena::Arena arena;
};

struct Trajectory {
  std::vector<Pose> core;
  std::vector<std::vector<double>> joints;
};

Trajectory recolabTrajectory(const Case& c, const sim::SimConfig& config, double seconds) {
  sim::Simulation s(c.robot, c.arena, config);
  sim::EvaluateOptions opt;
  opt.seconds = seconds;
  opt.recordSamples = true;
  const sim::EvaluationOutcome o = sim::runEpisode(s, c.robot.brain, opt);
  Trajectory t;
  for (const auto& smp : o.recording.samples) {
    t.core.push_back({smp.core.x, smp.core.y, smp.core.z, smp.core.yaw});
    t.joints.push_back(smp.joints);
  }
  return t;
}

Trajectory mujocoTrajectory(MujocoRobot& mj, const sim::SimConfig& config, double seconds) {
  const int steps = static_cast<int>(std::round(seconds / config.controlPeriod()));
  mj.reset();
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    mj.stepControl();
    t.core.push_back(mj.corePose());
    t.joints.push_back(mj.jointAngles());
  }
  return t;
}

struct Agreement {
  double positionRms = 0, positionMax = 0, angleRmsDeg = 0, angleMaxDeg = 0, yawRmsDeg = 0;
  double recolabTravel = 0, mujocoTravel = 0;
};

Agreement compare(const Trajectory& a, const Trajectory& b) {
  Agreement r;
  const std::size_t n = std::min(a.core.size(), b.core.size());
  double sp = 0, sa = 0, sy = 0;
  std::size_t na = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = a.core[i].x - b.core[i].x, dy = a.core[i].y - b.core[i].y,
                 dz = a.core[i].z - b.core[i].z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    sp += d2;
    r.positionMax = std::max(r.positionMax, std::sqrt(d2));
    const double yaw = std::remainder(a.core[i].yaw - b.core[i].yaw, 2 * std::numbers::pi);
    sy += yaw * yaw;
    for (std::size_t j = 0; j < a.joints[i].size() && j < b.joints[i].size(); ++j) {
      const double e = (a.joints[i][j] - b.joints[i][j]) * kRadToDeg;
      sa += e * e;
      r.angleMaxDeg = std::max(r.angleMaxDeg, std::abs(e));
      ++na;
    }
  }
  if (n > 0) {
    r.positionRms = std::sqrt(sp / static_cast<double>(n));
    r.yawRmsDeg = std::sqrt(sy / static_cast<double>(n)) * kRadToDeg;
    r.recolabTravel = std::hypot(a.core[n - 1].x - a.core[0].x, a.core[n - 1].y - a.core[0].y);
    r.mujocoTravel = std::hypot(b.core[n - 1].x - b.core[0].x, b.core[n - 1].y - b.core[0].y);
  }
  if (na > 0) r.angleRmsDeg = std::sqrt(sa / static_cast<double>(na));
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

std::string firstLine(const std::string& file, const std::string& prefix) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "";
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct Options {
  std::vector<std::string> cases = {"starfish", "learn10"};
  std::string robotFile, arenaFile = "open";
  double seconds = 100.0, compareSeconds = 1.0;
  int repeats = 5;
  std::string writeMjcf;
  bool json = false, trace = false;
  MjcfOptions mjcf;
  double kvTarget = 1.0;
  double fixedKv = 0.0;  ///< > 0: this gain for every servo instead of servoGains
  Options() { mjcf.armature = kDefaultArmature; }
};

[[noreturn]] void usage(const std::string& why) {
  // --help: the usage on stdout, exit 0; a misuse: the reason and the usage on stderr, exit 2.
  std::ostream& out = why.empty() ? std::cout : std::cerr;
  if (!why.empty()) out << "recolab-bench-mujoco: " << why << "\n";
  out << "usage: recolab-bench-mujoco [--case starfish|learn10|all] [--robot FILE [--arena NAME|FILE]]\n"
      << "         [--seconds S] [--compare-seconds S] [--repeats N] [--write-mjcf FILE] [--json] [--trace]\n"
      << "         [--armature KGM2] [--kv-target X | --kv GAIN] [--integrator Euler|implicit]\n"
      << "         [--solref TIME DAMPING] [--iterations N] [--tolerance T] [--no-hinge-pairs]\n"
      << "See tools/bench-mujoco/README.md.\n";
  std::exit(why.empty() ? 0 : 2);
}

Options parse(int argc, char** argv) {
  Options o;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) usage(std::string(argv[i]) + " needs a value");
    return argv[++i];
  };
  auto number = [&](int& i) {
    const std::string flag = argv[i];
    const std::string v = value(i);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) usage(flag + ": '" + v + "' is not a number");
    return x;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage("");
    } else if (a == "--case") {
      const std::string v = value(i);
      if (v == "all")
        o.cases = {"starfish", "learn10"};
      else if (v == "starfish" || v == "learn10")
        o.cases = {v};
      else
        usage("--case: '" + v + "' is not starfish, learn10 or all");
    } else if (a == "--robot") {
      o.robotFile = value(i);
      o.cases = {"file"};
    } else if (a == "--arena") {
      o.arenaFile = value(i);
    } else if (a == "--seconds") {
      o.seconds = number(i);
    } else if (a == "--compare-seconds") {
      o.compareSeconds = number(i);
    } else if (a == "--repeats") {
      o.repeats = static_cast<int>(number(i));
    } else if (a == "--write-mjcf") {
      o.writeMjcf = value(i);
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--kv") {
      o.fixedKv = number(i);
    } else if (a == "--integrator") {
      o.mjcf.integrator = value(i);
      if (o.mjcf.integrator != "Euler" && o.mjcf.integrator != "implicit")
        usage("--integrator: Euler or implicit");
    } else if (a == "--trace") {
      o.trace = true;
    } else if (a == "--no-hinge-pairs") {
      o.mjcf.hingePairs = false;
    } else if (a == "--armature") {
      o.mjcf.armature = number(i);
    } else if (a == "--kv-target") {
      o.kvTarget = number(i);
    } else if (a == "--solref") {
      o.mjcf.solrefTime = number(i);
      o.mjcf.solrefDamping = number(i);
    } else if (a == "--iterations") {
      o.mjcf.iterations = static_cast<int>(number(i));
    } else if (a == "--tolerance") {
      o.mjcf.tolerance = number(i);
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  if (!(o.seconds > 0) || !(o.compareSeconds > 0)) usage("--seconds and --compare-seconds must be positive");
  if (o.repeats < 1 || o.repeats > 100) usage("--repeats: must be in 1..100");
  if (!(o.kvTarget > 0 && o.kvTarget < 2)) usage("--kv-target: must be in (0, 2), explicit Euler's bound");
  if (o.mjcf.armature < 0) usage("--armature: must not be negative");
  if (o.mjcf.iterations < 1) usage("--iterations: must be at least 1");
  if (!(o.mjcf.solrefTime > 0) || !(o.mjcf.solrefDamping > 0))
    usage("--solref: both values must be positive");
  return o;
}

Case loadCase(const std::string& name, const Options& o) {
  Case c;
  c.name = name;
  if (name == "starfish") {
    c.robot = robot::loadRobot(std::string(RECOLAB_BENCH_SOURCE_DIR) +
                               "/tests/data/robogen/walkingStarfish/robot.json");
    c.arena = arena::loadArena(std::string(RECOLAB_BENCH_SOURCE_DIR) + "/tests/data/robogen/flat-arena.json");
  } else if (name == "learn10") {
    c.robot = cli::learningReferenceRobot(10);
    c.arena = arena::loadArena(resolveData("open", "arenas", ".json"));
  } else {
    c.robot = robot::loadRobot(o.robotFile);
    c.name = c.robot.name;
    c.arena = arena::loadArena(resolveData(o.arenaFile, "arenas", ".json"));
  }
  return c;
}

int run(const Options& o) {
  const sim::SimConfig config;  // ReCoLab's defaults: the recolab engine, 5 ms, 25 Hz, RoboGen's servo
  const std::string machine = firstLine("/proc/cpuinfo", "model name");
  const std::string loadBefore = loadAverage();
  Json report;
  report["mujoco"] = mj_versionString();
  report["machine"] = machine;
  report["loadBefore"] = loadBefore;
  report["seconds"] = o.seconds;
  report["repeats"] = o.repeats;
  report["solver"] = {{"name", "Newton"},
                      {"iterations", o.mjcf.iterations},
                      {"tolerance", o.mjcf.tolerance},
                      {"integrator", o.mjcf.integrator},
                      {"cone", "pyramidal"},
                      {"solref", {o.mjcf.solrefTime, o.mjcf.solrefDamping}},
                      {"armature", o.mjcf.armature},
                      {"hingePairs", o.mjcf.hingePairs},
                      {"kvTarget", o.kvTarget}};
  bool allClose = true;
  if (!o.json)
    std::printf("MuJoCo %s, %s, load %s\n", mj_versionString(), machine.c_str(), loadBefore.c_str());

  for (const std::string& name : o.cases) {
    const Case c = loadCase(name, o);
    const sim::detail::RobotModel model =
        sim::detail::buildRobotModel(c.robot.body, sim::detail::PoseSource::RobogenFloat);
    for (const auto& j : model.joints) {
      if (j.rotation)
        throw Error(c.name + ": part '" + j.partId +
                    "' has a rotational motor (rotator, wheel or wheg), which this benchmark does not drive");
    }
    MjcfOptions mo = o.mjcf;
    mo.kv = o.fixedKv > 0 ? std::vector<double>(model.motorJoints.size(), o.fixedKv)
                          : servoGains(c.robot, model, c.arena, config, mo, o.kvTarget);
    MujocoRobot mj(c.robot, model, c.arena, config, mo);
    if (!o.writeMjcf.empty()) {
      const std::string file = o.cases.size() > 1 ? o.writeMjcf + "." + c.name + ".xml" : o.writeMjcf;
      std::ofstream out(file);
      out << mj.mjcf().xml;
      if (!out) throw Error("cannot write " + file);
    }

    // 1. Agreement over the first second.
    const Trajectory ta = recolabTrajectory(c, config, o.compareSeconds);
    const Trajectory tb = mujocoTrajectory(mj, config, o.compareSeconds);
    if (o.trace) {
      // Per control step of the compared time: hinge angles (rad) and core height (m), ReCoLab/MuJoCo.
      for (std::size_t i = 0; i < ta.joints.size() && i < tb.joints.size(); ++i) {
        std::printf("trace %s %zu:", c.name.c_str(), i);
        for (std::size_t j = 0; j < ta.joints[i].size(); ++j)
          std::printf(" %.3f/%.3f", ta.joints[i][j], tb.joints[i][j]);
        std::printf("  z %.4f/%.4f\n", ta.core[i].z, tb.core[i].z);
      }
    }
    const Agreement ag = compare(ta, tb);
    const double positionTolerance = kComparePositionFloor + kComparePositionShare * ag.recolabTravel;
    const bool close =
        ag.positionRms <= positionTolerance && ag.angleRmsDeg <= kCompareAngleTolerance && mj.finite();
    allClose = allClose && close;

    // 2. Timing: the same simulated time on each engine, alternating, whole control loop (brain, sensors).
    sim::Simulation rs(c.robot, c.arena, config);
    sim::EvaluateOptions eo;
    eo.seconds = o.seconds;
    std::vector<double> rRate, mRate;
    double mjIterations = 0, mjContacts = 0, recolabTravel = 0, mujocoTravel = 0;
    bool mjFinite = true;
    for (int r = 0; r < o.repeats; ++r) {
      const std::uint64_t s0 = rs.physicsSteps();
      const double c0 = cpuSeconds();
      const sim::EvaluationOutcome out = sim::runEpisode(rs, c.robot.brain, eo);
      const double c1 = cpuSeconds();
      rRate.push_back(static_cast<double>(rs.physicsSteps() - s0) / (c1 - c0));
      recolabTravel = std::hypot(out.end.x - out.start.x, out.end.y - out.start.y);

      const std::uint64_t m0 = mj.steps();
      const long long i0 = mj.solverIterations(), k0 = mj.contacts();
      const int controls = static_cast<int>(std::round(o.seconds / config.controlPeriod()));
      const double c2 = cpuSeconds();
      mj.reset();
      const Pose start = mj.corePose();
      for (int k = 0; k < controls; ++k) mj.stepControl();
      const double c3 = cpuSeconds();
      const auto steps = static_cast<double>(mj.steps() - m0);
      mRate.push_back(steps / (c3 - c2));
      mjIterations = static_cast<double>(mj.solverIterations() - i0) / steps;
      mjContacts = static_cast<double>(mj.contacts() - k0) / steps;
      const Pose end = mj.corePose();
      mujocoTravel = std::hypot(end.x - start.x, end.y - start.y);
      mjFinite = mjFinite && mj.finite();
    }
    // The share of MuJoCo's loop spent in mj_step (the rest: servo law, IMU, sensors, brain), in a separate
    // run so the timed runs above carry no extra clock reads.
    double mjStepShare = 0;
    {
      const int controls = static_cast<int>(std::round(o.seconds / config.controlPeriod()));
      mj.timeSteps(true);
      const double before = mj.stepSeconds();
      const double c0 = cpuSeconds();
      mj.reset();
      for (int k = 0; k < controls; ++k) mj.stepControl();
      mjStepShare = (mj.stepSeconds() - before) / (cpuSeconds() - c0);
      mj.timeSteps(false);
    }
    const double rMed = median(rRate), mMed = median(mRate);
    // Each repeat's two runs are adjacent in time, so their ratio sees the same machine load.
    std::vector<double> pairRatios;
    for (std::size_t i = 0; i < rRate.size(); ++i) pairRatios.push_back(rRate[i] / mRate[i]);
    const double pairRatio = median(pairRatios);
    Json jc = {{"robot", c.name},
               {"parts", body::stats(c.robot.body).parts},
               {"bodies", mj.mjcf().bodies},
               {"hinges", mj.mjcf().joints},
               {"motors", model.motorJoints.size()},
               {"contactPairs", mj.mjcf().pairs},
               {"mass", mj.mjcf().mass},
               {"kv", mo.kv},
               {"agreement",
                {{"seconds", o.compareSeconds},
                 {"corePositionRms", ag.positionRms},
                 {"corePositionMax", ag.positionMax},
                 {"coreYawRmsDeg", ag.yawRmsDeg},
                 {"hingeAngleRmsDeg", ag.angleRmsDeg},
                 {"hingeAngleMaxDeg", ag.angleMaxDeg},
                 {"recolabTravel", ag.recolabTravel},
                 {"mujocoTravel", ag.mujocoTravel},
                 {"corePositionTolerance", positionTolerance},
                 {"hingeAngleToleranceDeg", kCompareAngleTolerance},
                 {"close", close}}},
               {"recolabStepsPerSecond", rRate},
               {"mujocoStepsPerSecond", mRate},
               {"recolabMedian", rMed},
               {"mujocoMedian", mMed},
               {"ratio", rMed / mMed},
               {"pairRatios", pairRatios},
               {"pairRatioMedian", pairRatio},
               {"mujocoSolverIterationsPerStep", mjIterations},
               {"mujocoContactsPerStep", mjContacts},
               {"mujocoSolverIterationsMax", mj.maxSolverIterations()},
               {"mujocoStepShare", mjStepShare},
               {"recolabTravel", recolabTravel},
               {"mujocoTravel", mujocoTravel},
               {"mujocoFinite", mjFinite}};
    report["cases"].push_back(jc);
    if (!o.json) {
      std::printf("\n%s: %d bodies, %d hinges (%zu servos), %d explicit hinge pairs, %.4f kg\n",
                  c.name.c_str(), mj.mjcf().bodies, mj.mjcf().joints, model.motorJoints.size(),
                  mj.mjcf().pairs, mj.mjcf().mass);
      std::printf(
          "  first %.2g s: core position RMS %.2f mm (max %.2f), yaw RMS %.2f deg, hinge angle RMS %.2f deg "
          "(max %.2f); travel ReCoLab %.1f mm, MuJoCo %.1f mm; tolerance %.1f mm, %.0f deg: %s\n",
          o.compareSeconds, ag.positionRms * 1e3, ag.positionMax * 1e3, ag.yawRmsDeg, ag.angleRmsDeg,
          ag.angleMaxDeg, ag.recolabTravel * 1e3, ag.mujocoTravel * 1e3, positionTolerance * 1e3,
          kCompareAngleTolerance, close ? "close" : "FAR OFF");
      std::printf(
          "  %g s x %d, alternating: ReCoLab (recolab engine) %.0f steps/s, MuJoCo (Newton) %.0f steps/s, "
          "ratio %.2f (median of the %d paired ratios %.2f)\n",
          o.seconds, o.repeats, rMed, mMed, rMed / mMed, o.repeats, pairRatio);
      std::printf(
          "  MuJoCo: %.2f solver iterations (at most %d) and %.2f contacts per step, %.0f %% of its loop in "
          "mj_step; %g s travel ReCoLab %.3f m, MuJoCo %.3f m%s\n",
          mjIterations, mj.maxSolverIterations(), mjContacts, 100 * mjStepShare, o.seconds, recolabTravel,
          mujocoTravel, mjFinite ? "" : " (NOT FINITE)");
    }
  }
  report["loadAfter"] = loadAverage();
  report["close"] = allClose;
  if (o.json)
    std::cout << report.dump(2) << "\n";
  else
    std::printf("\nload after %s\n", loadAverage().c_str());
  return allClose ? 0 : 1;
}

}  // namespace
}  // namespace recolab::bench

int main(int argc, char** argv) {
  try {
    return recolab::bench::run(recolab::bench::parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "recolab-bench-mujoco: " << e.what() << "\n";
    return 2;
  }
}
