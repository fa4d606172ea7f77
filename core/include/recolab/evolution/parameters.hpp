// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The experiment's parameters described once: for every field of the experiment file its group, label,
/// unit, range or choices, meaning and when it applies. The range checks of experimentProblems(), the
/// workbench's form (its groups, hints and tooltips) and docs/parameters.md all come from this table; the
/// defaults are a default-constructed Experiment's.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/range.hpp"
#include "recolab/evolution/experiment.hpp"

namespace recolab::evolution {

/// How a field is typed in the experiment file.
enum class ParameterKind {
  Bool,     ///< true / false
  Integer,  ///< a whole number
  Real,     ///< a number
  Text,     ///< free text (a name, a goal, a file)
  Choice,   ///< one of `choices`
  List,     ///< a list of words
  Object    ///< a whole sub-document edited elsewhere (the arena)
};

/// The groups, in the order the experiment reads: the experiment itself (name, seed, arena, goal), then
/// evolution, body, brain, fitness, learning and simulation.
struct ParameterGroup {
  std::string_view key;    ///< the JSON section ("ea", "body", ...; "general" for the top-level fields)
  std::string_view title;  ///< "Evolution", "Body", ...
};
const std::vector<ParameterGroup>& parameterGroups();

struct Parameter {
  std::string pointer;  ///< JSON pointer into the experiment file ("/ea/mu")
  std::string group;    ///< ParameterGroup::key
  ParameterKind kind = ParameterKind::Real;
  std::string label;                 ///< "Population μ"
  std::string unit;                  ///< "s", "m/s", "robots"; empty when none
  std::optional<ValueRange> range;   ///< of a number; text(integer) as the form and docs write it
  std::vector<std::string> choices;  ///< Choice: the accepted words, in the order offered
  std::string meaning;               ///< one or two sentences
  std::string rule;                  ///< a check involving other fields ("at least minParts"); empty if none
  std::string applies;  ///< when the field has an effect ("with lifetime learning on"); empty: always
  /// Why the field has no effect on `e` (e.g. "applies only with lifetime learning on"); empty when it does.
  std::string (*inapplicable)(const Experiment& e) = nullptr;

  /// The default: a default-constructed Experiment's value at `pointer`.
  Json defaultValue() const;
  /// The range as the form, the help and the docs write it ("[1, 1000]", "≥ 0"); empty without a range.
  std::string rangeText() const;
  /// Empty when the field applies to `e`, else why not.
  std::string whyInapplicable(const Experiment& e) const { return inapplicable ? inapplicable(e) : ""; }
};

/// Every field of the experiment file (besides "format" and "version"), group by group in parameterGroups()
/// order, within a group in the order the form and the reference show them.
const std::vector<Parameter>& experimentParameters();
/// The table's entry for `pointer`, or nullptr.
const Parameter* findParameter(std::string_view pointer);

/// Every problem of an experiment, in the table's order, at most one per field: values outside the table's
/// ranges, the checks between fields ((μ,λ) needs λ ≥ μ, minParts ≤ maxParts, the planning grid's size,
/// the stochastic method's brain), the goal (named or X,Y, inside the arena, not in an obstacle, reachable)
/// and the seed robots. Empty when the experiment can run. `validateExperiment` throws the first of them.
std::vector<FieldError> experimentProblems(const Experiment& e);
/// The same for an experiment file's JSON (e.g. the workbench's form), every out-of-range or unknown value
/// reported at once: the fields the table can check are checked first, then the rest is decoded with their
/// defaults in place of the bad values and checked as above. Problems not tied to a field have an empty path.
/// `decoded`, if given, receives that experiment when it could be decoded (what applies to it, e.g.).
std::vector<FieldError> experimentProblems(const Json& j, const std::string& source,
                                           const std::filesystem::path& baseDir = {},
                                           std::optional<Experiment>* decoded = nullptr);

/// What a run of `e` costs: `robots` = μ + λ·generations evaluated, each in `trials` trials of sim.seconds
/// (twice with lifetime learning: before and after it) plus, with learning, episodes × episodeSeconds.
struct RunCost {
  long long robots = 0;
  long long evaluations = 0;      ///< robots × trials (fitness trials; learning's episodes not counted)
  double simulatedSeconds = 0.0;  ///< simulated time of the whole run, s
  /// Wall time at `speed` simulated seconds per wall second per thread on `threads` threads, s.
  double wallSeconds(double speed, int threads) const;
};
RunCost runCost(const Experiment& e);

/// Simulated seconds per wall second of one thread evaluating random robots of `e` (its body settings,
/// engine and simulation settings, arena) for about `budgetSeconds` of wall time. Learning and the fitness
/// are left out: the physics is what a run's time goes to.
double measureSimulationSpeed(const Experiment& e, double budgetSeconds = 0.5);

/// docs/parameters.md: the reference of every field, from the table.
std::string parametersReference();

}  // namespace recolab::evolution
