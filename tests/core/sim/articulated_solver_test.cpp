// SPDX-License-Identifier: GPL-3.0-or-later
// The recolab engine's articulated solver (JointSolver::Articulated) against a second method: the direct
// solver run to convergence (1000 iterations a step) on RoboGen's own robots. The articulated solver reaches
// that solution at the default 20 iterations where the direct solver does not (rotators turning loaded
// limbs), keeps every hinge together, and agrees with it where both converge (the walking starfish).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "recolab/arena/arena.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::sim {
namespace {

std::filesystem::path data(const std::string& set, const std::string& name) {
  return std::filesystem::path(RECOLAB_TEST_DATA_DIR) / "data" / set / name;
}

EvaluationOutcome run(const std::string& set, const std::string& name, JointSolver solver, int iterations,
                      double seconds) {
  const robot::Robot robot = robot::loadRobot(data(set, name) / "robot.json");
  const arena::Arena arena = arena::loadArena(data("robogen", "flat-arena.json"));
  SimConfig config;
  config.jointSolver = solver;
  config.solverIterations = iterations;
  config.seconds = seconds;
  // The solvers are compared on one model: the direct solver's friction rows follow their contacts'
  // current normal impulses, as the articulated solver's "coupled" bounds do.
  config.frictionBounds = FrictionBounds::Coupled;
  Simulation simulation(robot, arena, config);
  EvaluateOptions options;
  options.recordSamples = true;
  EvaluationOutcome out = runEpisode(simulation, robot.brain, options);
  EXPECT_TRUE(out.valid) << name << ": " << out.invalidReason;
  return out;
}

// The largest RMS difference of one motor's angle between two runs, degrees (angles wrapped: a rotator turns
// round and round).
double worstJointRms(const EvaluationOutcome& a, const EvaluationOutcome& b) {
  const auto& sa = a.recording.samples;
  const auto& sb = b.recording.samples;
  EXPECT_EQ(sa.size(), sb.size());
  const std::size_t n = std::min(sa.size(), sb.size());
  if (n == 0) return std::nan("");
  double worst = 0;
  for (std::size_t m = 0; m < sa[0].joints.size(); ++m) {
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double e = std::remainder(sa[j].joints[m] - sb[j].joints[m], 2 * std::numbers::pi);
      sum += e * e;
    }
    worst = std::max(worst, std::sqrt(sum / static_cast<double>(n)) * 180 / std::numbers::pi);
  }
  return worst;
}

double distance(const EvaluationOutcome& o) {
  return std::hypot(o.end.x - o.start.x, o.end.y - o.start.y);
}

// A parts robot over 4 s on the direct solver at 1000 iterations (converged), the articulated solver at 20
// and the direct one at 20, with the two 20-iteration runs' worst motor RMS against the converged one.
struct AgainstConverged {
  EvaluationOutcome converged, articulated, direct;
  double articulatedRms = 0, directRms = 0;
};
AgainstConverged againstConverged(const std::string& name) {
  const double seconds = 4;
  AgainstConverged r;
  r.converged = run("robogen-parts", name, JointSolver::Direct, 1000, seconds);
  r.articulated = run("robogen-parts", name, JointSolver::Articulated, 20, seconds);
  r.direct = run("robogen-parts", name, JointSolver::Direct, 20, seconds);
  r.articulatedRms = worstJointRms(r.articulated, r.converged);
  r.directRms = worstJointRms(r.direct, r.converged);
  return r;
}

TEST(ArticulatedSolver, ReachesTheConvergedRotatorsAtTwentyIterationsWhereTheDirectSolverDoesNot) {
  // parts-rotators: rotators on the core turn bricks that touch the floor.
  const AgainstConverged r = againstConverged("parts-rotators");
  EXPECT_LT(r.articulatedRms, 2.0) << "articulated, 20 iterations, against direct, 1000";
  // The case is a real test of convergence: 20 direct iterations leave the rotators behind.
  EXPECT_GT(r.directRms, 4.0) << "direct, 20 iterations, against direct, 1000";
  // Its displacement, what is left of 0.30-0.34 m of turning on the spot, follows the rounding: 20.2-29.9
  // mm at 20-1000 articulated iterations, on physics revision 10 (its rows coupled from their responses) as
  // on 11 (through the hinge factor; 24.6 mm at 1000 on both), against the direct solver's 17.5 mm
  // converged (measured 2026-12-25). Within 15 mm of it is what the solver, not the rounding, decides.
  EXPECT_NEAR(distance(r.articulated), distance(r.converged), 0.1 * distance(r.converged) + 0.015);
}

TEST(ArticulatedSolver, HalvesTheErrorOfTheDirectSolverOnARotatorRollingABrick) {
  // parts-mixed: a rotator on the core turns a brick that drags on the floor. Its motor row and the brick's
  // friction rows are nearly dependent, the pivoting often does not settle and Gauss-Seidel finishes those
  // steps: the articulated solver is not converged here, but much closer than the direct one.
  const AgainstConverged r = againstConverged("parts-mixed");
  EXPECT_GT(r.directRms, 20.0);
  EXPECT_LT(r.articulatedRms, 0.5 * r.directRms);
}

TEST(ArticulatedSolver, AgreesWithTheConvergedDirectSolverOnTheWalkingStarfish) {
  const double seconds = 4;
  const auto converged = run("robogen", "walkingStarfish", JointSolver::Direct, 1000, seconds);
  const auto articulated = run("robogen", "walkingStarfish", JointSolver::Articulated, 20, seconds);
  EXPECT_LT(worstJointRms(articulated, converged), 2.0);
  EXPECT_NEAR(distance(articulated), distance(converged), 0.1 * distance(converged));
}

TEST(ArticulatedSolver, KeepsEveryHingeTogether) {
  // The cart's wheels and the wheg car's spokes load their axles sideways; the starfish walks on its hinges.
  // The simulation turns invalid the moment a hinge's two sides are further apart than maxSeparation.
  for (const auto& [set, name] :
       {std::pair{"robogen-parts", "parts-cart"}, std::pair{"robogen-parts", "parts-whegs"},
        std::pair{"robogen", "walkingStarfish"}}) {
    const robot::Robot robot = robot::loadRobot(data(set, name) / "robot.json");
    const arena::Arena arena = arena::loadArena(data("robogen", "flat-arena.json"));
    SimConfig config;
    config.jointSolver = JointSolver::Articulated;
    config.maxSeparation = 1e-3;
    Simulation simulation(robot, arena, config);
    std::vector<double> outputs(static_cast<std::size_t>(simulation.motorCount()));
    for (int c = 0; c < 200 && simulation.valid(); ++c) {
      for (std::size_t k = 0; k < outputs.size(); ++k)
        outputs[k] = 0.5 + 0.45 * std::sin(0.3 * c + static_cast<double>(k));
      simulation.setMotorTargets(outputs);
      simulation.stepControl();
    }
    EXPECT_TRUE(simulation.valid()) << name << ": " << simulation.invalidReason();
    EXPECT_GT(simulation.time(), 7.9) << name;
  }
}

TEST(ArticulatedSolver, IsNamedInSettingsAndTheErrorListsEverySolver) {
  const Json ok = Json::parse(R"({"jointSolver": "articulated"})");
  EXPECT_EQ(simConfigFromJson(JsonCursor(ok, "sim.json")).jointSolver, JointSolver::Articulated);
  SimConfig c;
  c.jointSolver = JointSolver::Articulated;
  EXPECT_EQ(toJson(c).at("jointSolver"), "articulated");
  const Json bad = Json::parse(R"({"jointSolver": "exact"})");
  try {
    simConfigFromJson(JsonCursor(bad, "sim.json"));
    FAIL() << "accepted an unknown solver";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sim.json"), std::string::npos) << what;
    EXPECT_NE(what.find("\"articulated\", \"direct\" or \"sweeps\""), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace recolab::sim
