#pragma once
/// @file ReCoAl lifetime learning (OLPOMDP, thesis Algorithm 4, SPEC §6): before its fitness evaluation a
/// robot learns its controller's weights with a policy gradient; the learned weights can be written back
/// into its genome (Lamarckian) or not (Baldwinian).

#include <cstdint>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/common/json.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::learning {

/// Learning settings, part of the experiment file ("learning": {...}).
struct LearningConfig {
  bool enabled = false;         ///< off = "standard EA"
  int episodes = 3000;          ///< EP
  double episodeSeconds = 10.0; ///< s per episode
  double alpha = 0.01;          ///< learning rate
  double beta = 0.95;           ///< eligibility-trace discount
  std::string reward = "euclid";  ///< euclid (Eq. 5.23) | steer (Eq. 5.24) | sensor (Eq. 5.25)
  bool writeBack = true;        ///< Lamarckian (true) or Baldwinian (false)
  int recordMotorSteps = 250;   ///< control steps of motor signals kept for the first and last episode
  bool operator==(const LearningConfig&) const = default;
};
Json toJson(const LearningConfig& c);
LearningConfig learningConfigFromJson(const JsonCursor& c);

/// What learning did for one robot.
struct LearningResult {
  bool skipped = false;              ///< all-zero weights (bootstrapping) or learning disabled
  std::string skipReason;
  std::vector<float> episodeRewards; ///< total reward per episode
  /// Motor outputs of the first and last episode: recordMotorSteps × motors, row-major.
  std::vector<float> firstEpisodeMotors, lastEpisodeMotors;
  int motors = 0;
  brain::BrainGenome learned;        ///< the brain after learning (== input brain if skipped)
  bool valid = true;                 ///< false if the simulation diverged during learning
  std::string invalidReason;
};

/// Runs OLPOMDP on `sim` (built for the robot, reset per episode) starting from `brain`. Deterministic in
/// `seed`. Allocates nothing per control step.
LearningResult learn(sim::Simulation& sim, const brain::BrainGenome& brain, const arena::Goal& goal,
                     const LearningConfig& config, std::uint64_t seed);

/// Names of the registered rewards.
std::vector<std::string> rewardNames();

}  // namespace recolab::learning
