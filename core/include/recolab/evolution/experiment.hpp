// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file An experiment: every parameter of a run in one value type, stored as JSON (experiment files,
/// presets, the run database). One source of truth for each parameter's default.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/body.hpp"
#include "recolab/body/mutation.hpp"
#include "recolab/brain/brain.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/learning.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::evolution {

/// Evolutionary algorithm settings (SPEC §4; defaults = chapter 3, Table XI).
struct EaConfig {
  int mu = 20;       ///< population size
  int lambda = 20;   ///< children per generation
  bool plus = true;  ///< (μ+λ) if true, (μ,λ) if false (then λ ≥ μ)
  int generations = 100;
  double crossoverProbability = 0.0;
  bool evolveBody = true;  ///< false: brain only (bodies fixed)
  bool operator==(const EaConfig&) const = default;
};

struct BodyConfig {
  int minParts = 2,
      maxParts = 10;  ///< random initial bodies: parts besides the core (RoboGen's numInitialParts)
  /// Whether minParts and maxParts count the core too, as ReCoLab 0.2.0 and earlier did (runs stored without
  /// this field: RunStore::experiment sets it). RoboGen's numInitialParts, and so the thesis's Table XI
  /// "2:10", does not count the core (RoboGen's Mutator::growBodyRandomly adds 2 to 10 parts to the core).
  bool initialPartsIncludeCore = false;
  /// How bodies are built: RoboGen's build (default; physics revision 4 on) or Recolab3, which runs stored
  /// with revisions 1-3 keep (RunStore::experiment fills it in for them).
  body::BodyModel model = body::BodyModel::Robogen;
  body::BodyConstraints constraints;
  body::BodyMutationConfig mutation;
  bool operator==(const BodyConfig&) const = default;
};

struct BrainConfig {
  brain::BrainKind kind = brain::BrainKind::Recurrent;
  brain::BrainMutationConfig mutation;
  bool operator==(const BrainConfig&) const = default;
};

struct Experiment {
  std::string name = "experiment";
  std::uint64_t seed = 1;
  EaConfig ea;
  BodyConfig body;
  BrainConfig brain;
  sim::SimConfig sim;
  std::string arenaFile = "open";  ///< shipped name or path; resolved by resolve()
  arena::Arena arena;              ///< the arena itself (stored inline so a run is self-contained)
  std::string goal;                ///< goal name in the arena or "X,Y"; empty for distance fitness
  fitness::FitnessConfig fitness;
  learning::LearningConfig learning;
  std::vector<std::string> seedRobots;  ///< robot files put into the first population
  bool operator==(const Experiment&) const = default;

  /// The goal as a point (throws Error if the fitness needs one and there is none).
  arena::Goal resolvedGoal() const;
};

Json toJson(const Experiment& e);
/// Decodes and validates (μ ≥ 1, λ ≥ 1, probabilities in [0,1], minParts ≤ maxParts, ...): FieldError names
/// the field. `baseDir` resolves relative arena/robot paths.
Experiment experimentFromJson(const JsonCursor& c, const std::filesystem::path& baseDir = {});
/// An experiment as a run stored with physics revision `physicsRevision` computed it (a run database's, a
/// study run summary's): every setting its JSON does not name gets that revision's value
/// (sim::applyRevision); `recolab3Bodies` for runs of revision 3 or earlier, which built Recolab3 bodies
/// unless the body names its model; experiments stored by ReCoLab 0.2.0 and earlier, which name no
/// `initialPartsIncludeCore`, counted the core among the initial parts.
Experiment storedExperimentFromJson(const JsonCursor& c, int physicsRevision, bool recolab3Bodies = false);
Experiment loadExperiment(const std::filesystem::path& file);
void saveExperiment(const std::filesystem::path& file, const Experiment& e);

/// Checks everything that can be checked before work starts: goal exists and is not inside an obstacle, the
/// goal is reachable by A* (for goal-based fitness), seed robots load and fit the constraints. Throws Error.
void validateExperiment(const Experiment& e);

/// How the initial population's random robots are made: the experiment's part range, brain kind, body
/// constraints and brain mutation settings.
robot::RandomRobotConfig randomRobotConfig(const Experiment& e);

/// Shipped presets ("ch3", "ch4", "ch5", "default"): presets/<name>.json.
Experiment loadPreset(const std::string& name);
std::vector<std::string> presetNames();

}  // namespace recolab::evolution
