// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Evaluating one robot: (optional) lifetime learning, then TR fitness trials. A pure function of
/// (experiment, robot, run seed): any executor — threads or MPI ranks — gets identical results.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "recolab/evolution/experiment.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::evolution {

struct EvaluationResult {
  std::uint64_t robotId = 0;
  bool valid = true;
  std::string invalidReason;
  fitness::Score score;                         ///< best trial
  std::optional<double> fitnessBeforeLearning;  ///< when learning ran
  std::optional<learning::LearningResult> learning;
  double seconds = 0.0;  ///< wall-clock cost of this evaluation (not part of results)
  bool operator==(const EvaluationResult& o) const;  ///< compares everything but `seconds`
};
Json toJson(const EvaluationResult& r);
EvaluationResult evaluationResultFromJson(const JsonCursor& c);

/// JSON of the parts of a result (also used by the run database). Terms keep their order:
/// [["f_a", 3.1], ["f_g", 0], ...].
Json scoreToJson(const fitness::Score& s);
fitness::Score scoreFromJson(const JsonCursor& c);
Json termsToJson(const std::vector<std::pair<std::string, double>>& terms);
std::vector<std::pair<std::string, double>> termsFromJson(const JsonCursor& c);
Json learningResultToJson(const learning::LearningResult& l);
learning::LearningResult learningResultFromJson(const JsonCursor& c);

/// Learning (if enabled) then fitness. Never throws for a bad robot: an unbuildable or diverging robot is
/// returned invalid with fitness 0 and the reason.
EvaluationResult evaluateRobot(const Experiment& experiment, const robot::Robot& robot,
                               std::uint64_t runSeed);

/// Re-runs the best trial of a robot with recording on (for plots and 3D replay).
sim::EvaluationOutcome replayRobot(const Experiment& experiment, const robot::Robot& robot,
                                   std::uint64_t runSeed, bool recordFrames);

}  // namespace recolab::evolution
