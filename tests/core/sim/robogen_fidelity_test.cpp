// SPDX-License-Identifier: GPL-3.0-or-later
// Golden fidelity tests of the motion: ReCoLab against reference data recorded from RoboGen itself
// (tests/data/robogen, see its README.md; recorded by tools/robogen-record.sh, compared interactively by
// tools/robogen-compare.sh). The geometry at t = 0 is tested in robogen_fidelity_geometry_test.cpp.
// 2. Motion: the walking starfish's hinge angles and displacement follow RoboGen's, on both engines.
// 3. The set: how well ReCoLab's 8 s displacements of every moving robot track RoboGen's (regression floor).
// 4. The part types beyond hinges, bricks, bars and sensors (tests/data/robogen-parts: wheels, whegs,
//    rotators, the IMU-less core): the motors' angles and the displacement over 8 s.
// 5. What an IR sensor reads when its ray passes through the robot's own parts.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "support/fixtures.hpp"
#include "support/robogen_reference.hpp"

namespace recolab::sim {
namespace {

using namespace recolab::test;

// ---- Thresholds -------------------------------------------------------------------------------------------

// Physics revision 9 on (RoboGen's float build emulated: sim.partPlacement "robogen"): starfish hinge
// angles within 0.59 (recolab) / 1.3 (bullet) degrees RMS; starfish displacement 2.116 (recolab) / 2.08
// (bullet) vs RoboGen's 2.120 m, racing fitness 2.003 / 1.97 vs 2.007 m (physics revision 11; revision 10's
// recolab engine 0.38 degrees, 2.11 m, 1.99 m).
constexpr double kHingeRmsDeg = 2.0;         // starfish hinge angles over 8 s
constexpr double kRelativeTolerance = 0.25;  // starfish displacement and racing fitness; the set's "within"

// The set of moving robots (index.csv moves = 1: 47 of the 95 recorded), on each engine with its default
// settings. The fidelity target is every robot's 8 s displacement within +-25 % of RoboGen's and a Spearman
// rank correlation >= 0.9, every robot staying valid. RoboGen does not meet the first against itself: each of
// the twelve perturbations of its start in sensitivity.csv (turns by 0.001-0.1 degrees, shifts by 1 um-0.1
// mm: physically nothing) leaves only 35-42 of the 47 within +-25 % (Spearman 0.92-0.98). 15 robots move by
// 0.06-1.81 times their recorded distance in RoboGen itself under one of them ("chaotic"; two perturbations,
// as recorded until 2026-12-25, found 11 of them), so the +-25 % target is asserted, in full, over the 32
// robots RoboGen reproduces itself under all twelve ("robust"); over the whole set with a regression floor
// under today's figure, and the Spearman target over both. Measured 2026-12-25 (physics revision 11): the
// recolab engine Spearman 0.973 over all 47, 42 within; robust Spearman 0.998, 32 of 32 within (revision
// 10: 0.973, 41; 0.997, 32). The bullet engine (RoboGen's contact model, revision 7; every step solved by
// Dantzig's pivoting, revision 10): 0.955, 40 within; robust 0.998, 32 of 32. Over the first 32 moving robots
// alone (recorded until 2026-12-24; revision 10): recolab 0.940 and 26 within, bullet 0.941 and 25 (revision
// 8, the exact layout: 0.936 and 24; revision 6's coupled bounds: 0.906 and 26; revision 5: 0.913 and 20).
// The whole set's figures are decided by the chaotic robots: moving the start by 1 um or 0.1 mm moved the
// first 32's Spearman between 0.86 and 0.95 on both engines (docs/fidelity.md), so a change of rounding may
// move them.
constexpr double kTargetSpearman = 0.9;       // all moving robots, and the robust ones, on either engine
constexpr int kRobotEngineWithinFloor = 38;   // of all 47 moving robots (42 today)
constexpr int kBulletEngineWithinFloor = 37;  // (40 today)
constexpr int kMaxInvalid = 0;                // target 0
constexpr int kMinMoving = 45;                // robots with moves = 1 in index.csv (47 today)
constexpr std::size_t kMinRobust = 20;        // the set: at least 20 moving robots (32 today)

// ---- Helpers ----------------------------------------------------------------------------------------------

// Ranks with ties sharing their mean rank (1-based).
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = mean;
    i = j + 1;
  }
  return r;
}

// Spearman's rank correlation: Pearson's correlation of the ranks.
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(ra.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    ma += ra[i] / n;
    mb += rb[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(RobogenSpearman, MatchesHandComputedValues) {
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0, test::kExact);
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, test::kExact);
  // d = (0, 0, 1, -1, 0): 1 - 6 * 2 / (5 * 24) = 0.9.
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {1, 2, 4, 3, 5}), 0.9, test::kExact);
}

// An 8 s run of a recorded robot in the flat arena with the default configuration.
struct RunResult {
  EvaluationOutcome outcome;
  std::vector<Eigen::Vector3d> finalRoots;
  std::vector<std::string> motorParts;  // ReCoLab's output order (body::ioLayout)
  double displacement() const {
    return std::hypot(outcome.end.x - outcome.start.x, outcome.end.y - outcome.start.y);
  }
};

RunResult run8s(const std::string& name, Engine engine, const std::string& set = kMainSet) {
  const robot::Robot robot = robot::loadRobot(dataDir(set) / name / "robot.json");
  SimConfig config;
  config.engine = engine;
  config.seconds = 8.0;
  Simulation simulation(robot, flatArena(), config);
  EvaluateOptions options;
  options.recordSamples = true;
  RunResult r;
  r.outcome = runEpisode(simulation, robot.brain, options);
  std::vector<LinkPose> links;
  simulation.linkPoses(links);
  r.finalRoots = partRoots(body::assemble(robot.body), links);
  for (const auto& c : body::ioLayout(robot.body).outputs) r.motorParts.push_back(c.partId);
  return r;
}

// ---- 2. Motion of the walking starfish --------------------------------------------------------------------

class StarfishMotion : public ::testing::TestWithParam<Engine> {};

INSTANTIATE_TEST_SUITE_P(RobogenFidelity, StarfishMotion, ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const ::testing::TestParamInfo<Engine>& info) {
                           return std::string(engineName(info.param));
                         });

TEST_P(StarfishMotion, HingeAnglesAndDisplacementFollowRobogen) {
  const std::string name = "walkingStarfish";
  const RobogenGeometry ref = readGeometry(name);
  const Trace trace = readTrace(name);
  const RunResult r = run8s(name, GetParam());
  ASSERT_TRUE(r.outcome.valid) << r.outcome.invalidReason;
  const auto& samples = r.outcome.recording.samples;
  // RoboGen's row j >= 1 is physics step 8j + 1: ReCoLab's sample j - 1 (after the hold step).
  ASSERT_EQ(trace.rows.size(), samples.size() + 1);
  ASSERT_EQ(ref.hinges.size(), r.motorParts.size());
  for (const auto& h : ref.hinges) {
    SCOPED_TRACE(h.part);
    const int col = trace.column("a" + std::to_string(h.motor));
    ASSERT_GE(col, 0);
    const auto it = std::find(r.motorParts.begin(), r.motorParts.end(), h.part);
    ASSERT_NE(it, r.motorParts.end());
    const auto motor = static_cast<std::size_t>(it - r.motorParts.begin());
    double sum = 0.0;
    for (std::size_t j = 1; j < trace.rows.size(); ++j) {
      const double e = samples[j - 1].joints.at(motor) - trace.rows[j][static_cast<std::size_t>(col)];
      sum += e * e;
    }
    const double rms = degrees(std::sqrt(sum / static_cast<double>(trace.rows.size() - 1)));
    std::cout << engineName(GetParam()) << " " << h.part << ": hinge RMS " << rms << " deg\n";
    EXPECT_LT(rms, kHingeRmsDeg);
  }

  const int cx = trace.column("x"), cy = trace.column("y");
  const auto& first = trace.rows.front();
  const auto& last = trace.rows.back();
  const double robogen = std::hypot(last[static_cast<std::size_t>(cx)] - first[static_cast<std::size_t>(cx)],
                                    last[static_cast<std::size_t>(cy)] - first[static_cast<std::size_t>(cy)]);
  std::cout << engineName(GetParam()) << " displacement " << r.displacement() << " m, RoboGen " << robogen
            << " m\n";
  EXPECT_NEAR(r.displacement(), robogen, kRelativeTolerance * robogen);

  // RoboGen's racing fitness: the nearest part root's horizontal distance from the start.
  const double racing = racingDistance(r.finalRoots, r.outcome.start);
  const double fitness = readFitness(name);
  std::cout << engineName(GetParam()) << " racing " << racing << " m, RoboGen " << fitness << " m\n";
  EXPECT_NEAR(racing, fitness, kRelativeTolerance * fitness);
}

// ---- 3. The set of moving robots --------------------------------------------------------------------------

class MovingRobots : public ::testing::TestWithParam<Engine> {};

INSTANTIATE_TEST_SUITE_P(RobogenFidelity, MovingRobots, ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const ::testing::TestParamInfo<Engine>& info) {
                           return std::string(engineName(info.param));
                         });

TEST_P(MovingRobots, DisplacementsOfTheMovingRobotsTrackRobogen) {
  const Engine engine = GetParam();
  const int floor = engine == Engine::Recolab ? kRobotEngineWithinFloor : kBulletEngineWithinFloor;
  std::vector<double> ours, theirs, oursRobust, theirsRobust;
  int within = 0, invalid = 0, robustWithin = 0;
  const std::set<std::string> robust = readRobust();
  std::ostringstream table;
  table << std::fixed << std::setprecision(3);
  table << "robot                  robogen  recolab  ratio\n";
  for (const auto& row : readIndex()) {
    if (!row.moves) continue;
    SCOPED_TRACE(row.name);
    const RunResult r = run8s(row.name, engine);
    if (!r.outcome.valid) {
      ++invalid;
      std::cout << row.name << " invalid: " << r.outcome.invalidReason << "\n";
    }
    const double d = r.displacement();
    ours.push_back(d);
    theirs.push_back(row.displacement);
    if (robust.count(row.name) > 0) {
      oursRobust.push_back(d);
      theirsRobust.push_back(row.displacement);
    }
    const double ratio = d / row.displacement;
    const bool ok = std::abs(ratio - 1.0) <= kRelativeTolerance;
    within += ok ? 1 : 0;
    const bool isRobust = robust.count(row.name) > 0;
    robustWithin += ok && isRobust ? 1 : 0;
    table << std::left << std::setw(22) << row.name << std::right << std::setw(9) << row.displacement
          << std::setw(9) << d << std::setw(7) << ratio << (ok ? "" : "  *")
          << (isRobust ? "" : "  (chaotic)") << (r.outcome.valid ? "" : "  invalid") << "\n";
  }
  ASSERT_GE(static_cast<int>(ours.size()), kMinMoving);
  const double rho = spearman(ours, theirs);
  const double rhoRobust = spearman(oursRobust, theirsRobust);
  table << engineName(engine) << " engine: Spearman " << rho << " over all, " << rhoRobust
        << " over the robust robots (target " << kTargetSpearman << " for both); " << within << " of "
        << ours.size() << " within +-" << kRelativeTolerance * 100 << " % (floor " << floor << "); "
        << robustWithin << " of the " << oursRobust.size()
        << " robots RoboGen reproduces itself (target all)\n";
  std::cout << table.str();
  RecordProperty("spearman", std::to_string(rho));
  RecordProperty("spearman_robust", std::to_string(rhoRobust));
  RecordProperty("within", std::to_string(within));
  RecordProperty("moving", std::to_string(ours.size()));
  RecordProperty("invalid", std::to_string(invalid));
  RecordProperty("robust_within", std::to_string(robustWithin));
  ASSERT_GE(oursRobust.size(), kMinRobust);
  EXPECT_GE(rho, kTargetSpearman);
  EXPECT_GE(rhoRobust, kTargetSpearman);
  EXPECT_GE(within, floor);
  EXPECT_EQ(static_cast<std::size_t>(robustWithin), oursRobust.size());
  EXPECT_LE(invalid, kMaxInvalid);
}

// ---- 4. Motion of the rotational parts ------------------------------------------------------------------

// Each recorded robot of the parts set over 8 s, on each engine: displacement against RoboGen's and every
// motor's angle RMS (differences wrapped to ±π, a wheel's angle going round): the car (wheels), RoboGen's
// example cart (IMU-less core, wheels, IR sensors), the wheg car, the IMU-less quadruped and the rotators
// that turn a loaded limb (parts-rotators, parts-mixed; physics revision 5 left their motors 11 and 105
// degrees RMS from RoboGen's at 20 iterations), see docs/fidelity.md.
class RotationalMotion : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(RobogenFidelity, RotationalMotion,
                         ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const auto& info) { return std::string(engineName(info.param)); });

TEST_P(RotationalMotion, WheelsWhegsAndTheImulessCoreMoveAsInRobogen) {
  const Engine engine = GetParam();
  struct Expect {
    const char* name;
    double maxRmsDeg;   // every motor
    bool displacement;  // the 8 s displacement within ±25 % of RoboGen's
  };
  // Physics revision 10 (measured 2026-12-24), worst motor RMS in degrees, robot / bullet engine: car 0.01 /
  // 0.01, cart 0.14 / 0.14, wheg car 0.02 / 0.02, quadruped 0.14 / 0.13, rotators 0.04 / 0.08, the rotator
  // rolling a brick 0.06 / 0.06. (Revision 6, recolab engine: 0.01, 0.14, 6.9, 0.16, 0.35 and 37; revision 9,
  // bullet engine: 11.5, 7.4, 103, 0.5, 21 and 77.) The rotators drag their bricks with stick and slip:
  // their displacement (0.86 / 0.95 of RoboGen's) is printed, not asserted, on the recolab engine.
  const bool robot = engine == Engine::Recolab;
  const std::vector<Expect> asserted{{"parts-car", 1.0, true},        {"parts-cart", 1.0, true},
                                     {"parts-whegs", 1.0, true},      {"parts-noimu-quad", 1.0, true},
                                     {"parts-rotators", 1.0, !robot}, {"parts-mixed", 1.0, true}};
  for (const auto& row : readIndex(kPartsSet)) {
    SCOPED_TRACE(row.name);
    const RobogenGeometry ref = readGeometry(row.name, kPartsSet);
    const Trace trace = readTrace(row.name, kPartsSet);
    const RunResult r = run8s(row.name, engine, kPartsSet);
    ASSERT_TRUE(r.outcome.valid) << r.outcome.invalidReason;
    const auto& samples = r.outcome.recording.samples;
    ASSERT_EQ(trace.rows.size(), samples.size() + 1);
    double worst = 0.0;
    for (const auto& h : ref.hinges) {
      const int col = trace.column("a" + std::to_string(h.motor));
      ASSERT_GE(col, 0);
      const auto it = std::find(r.motorParts.begin(), r.motorParts.end(), h.part);
      ASSERT_NE(it, r.motorParts.end()) << h.part;
      const auto motor = static_cast<std::size_t>(it - r.motorParts.begin());
      double sum = 0.0;
      for (std::size_t j = 1; j < trace.rows.size(); ++j) {
        const double e =
            std::remainder(samples[j - 1].joints.at(motor) - trace.rows[j][static_cast<std::size_t>(col)],
                           2 * std::numbers::pi);
        sum += e * e;
      }
      worst = std::max(worst, degrees(std::sqrt(sum / static_cast<double>(trace.rows.size() - 1))));
    }
    const double ratio = r.displacement() / row.displacement;
    std::cout << engineName(engine) << " engine, " << row.name << ": displacement " << r.displacement()
              << " m, RoboGen " << row.displacement << " m (ratio " << ratio << "), worst motor RMS " << worst
              << " deg\n";
    for (const auto& e : asserted) {
      if (row.name != e.name) continue;
      if (e.displacement) {
        EXPECT_NEAR(ratio, 1.0, kRelativeTolerance);
      }
      EXPECT_LT(worst, e.maxRmsDeg);
    }
  }
}

// ---- 5. What an IR sensor reads of several hits ---------------------------------------------------------

// RoboGen's IR sensor keeps the last contact ODE reports for its ray, and ODE reports the floor after the
// robot's own boxes (SimConfig::irHits). At the second control step of evolved-s11-g20 the ray of its IR
// sensor myid1011 (RoboGen's input 8) passes through two of the robot's boxes 7.5 cm away and reaches the
// floor at 19.7 cm: RoboGen reads the floor (trace.csv, 0.228 = 1 - 0.197 / 0.255). IrHits::Robogen reads
// it too; IrHits::Nearest reads the box (0.71).
class IrHitsMotion : public ::testing::TestWithParam<Engine> {};
INSTANTIATE_TEST_SUITE_P(RobogenFidelity, IrHitsMotion, ::testing::Values(Engine::Recolab, Engine::Bullet),
                         [](const auto& info) { return std::string(engineName(info.param)); });

TEST_P(IrHitsMotion, AnIrRayThroughTheRobotsOwnPartsReadsTheFloorAsInRobogen) {
  const std::string name = "evolved-s11-g20";
  const Trace trace = readTrace(name);
  const int column = trace.column("in8");
  ASSERT_GE(column, 0);
  ASSERT_GE(trace.rows.size(), 2u);
  const double robogen = trace.rows[1][static_cast<std::size_t>(column)];
  const robot::Robot robot = robot::loadRobot(dataDir() / name / "robot.json");
  const auto inputs = body::ioLayout(robot.body).inputs;
  const auto sensor =
      std::find_if(inputs.begin(), inputs.end(), [](const auto& c) { return c.partId == "myid1011"; });
  ASSERT_NE(sensor, inputs.end());
  const auto index = static_cast<std::size_t>(sensor - inputs.begin());
  auto read = [&](IrHits hits) {
    SimConfig config;
    config.engine = GetParam();
    config.seconds = 0.2;
    config.irHits = hits;
    Simulation simulation(robot, flatArena(), config);
    EvaluateOptions options;
    options.recordSamples = true;
    const EvaluationOutcome o = runEpisode(simulation, robot.brain, options);
    EXPECT_GE(o.recording.samples.size(), 2u);
    return o.recording.samples.size() < 2 ? std::nan("") : o.recording.samples[1].inputs.at(index);
  };
  EXPECT_NEAR(robogen, 0.228, 1e-3);
  EXPECT_NEAR(read(IrHits::Robogen), robogen, 0.01);  // the floor at 19.7 cm (robot 0.2292, bullet 0.2345)
  EXPECT_GT(read(IrHits::Nearest), 0.6);              // the robot's box at 7.5 cm
}

}  // namespace
}  // namespace recolab::sim
