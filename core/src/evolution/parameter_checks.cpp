// SPDX-License-Identifier: GPL-3.0-or-later
// The checks the parameter table drives: a range's test and text, the range problems of a value, the checks
// between fields, and every problem of an experiment file listed at once (experimentProblems).

#include "evolution/parameter_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "recolab/common/text.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/reward.hpp"

namespace recolab::evolution {

namespace {

using detail::kIntMax;

bool isNumeric(const Parameter& p) {
  return p.kind == ParameterKind::Integer || p.kind == ParameterKind::Real;
}

// The range problem of a numeric value, or "".
std::string rangeProblem(const Parameter& p, double v) {
  if (!p.range || p.range->contains(v)) return "";
  const ValueRange& r = *p.range;
  const bool integer = p.kind == ParameterKind::Integer;
  const bool aboveMin = r.minOpen ? v > r.min : v >= r.min;
  if (integer && !r.bounded(true) && aboveMin)  // beyond what an int holds
    return "is out of range: " + formatNumber(v) + " (at most " +
           std::to_string(static_cast<long long>(kIntMax)) + ")";
  const bool probability =
      r.min == 0.0 && r.max == 1.0 && !r.minOpen && !r.maxOpen && p.unit == "probability";
  return std::string(probability ? "a probability " : "") + r.problem(v, integer);
}

void add(std::vector<FieldError>& out, const std::string& source, const std::string& path,
         const std::string& reason) {
  for (const FieldError& f : out)
    if (f.path() == path) return;  // one problem per field: the first found
  out.emplace_back(source, path, reason);
}

// The range checks of the table on an experiment's JSON form. Learning settings are not checked while
// learning is off (they are ignored then).
void rangeProblems(const Experiment& e, const Json& j, const std::string& source,
                   std::vector<FieldError>& out) {
  for (const Parameter& p : experimentParameters()) {
    if (!isNumeric(p) || !p.range) continue;
    if (p.group == "learning" && !e.learning.enabled) continue;
    const auto ptr = Json::json_pointer(p.pointer);
    if (!j.contains(ptr) || !j.at(ptr).is_number()) continue;
    const std::string why = rangeProblem(p, j.at(ptr).get<double>());
    if (!why.empty()) add(out, source, p.pointer, why);
  }
}

// The checks between fields (and of names a registry knows).
void crossFieldProblems(const Experiment& e, const std::string& source, std::vector<FieldError>& out) {
  if (!e.ea.plus && e.ea.lambda < e.ea.mu)
    add(out, source, "/ea/lambda",
        "(mu,lambda) selection needs lambda >= mu, got lambda " + std::to_string(e.ea.lambda) + " < mu " +
            std::to_string(e.ea.mu));
  if (e.body.initialPartsIncludeCore && e.body.minParts < 1)
    add(out, source, "/body/minParts",
        "must be at least 1 when the count includes the core, got " + std::to_string(e.body.minParts));
  if (e.body.maxParts < e.body.minParts)
    add(out, source, "/body/maxParts",
        "must not be below minParts (" + std::to_string(e.body.minParts) + "), got " +
            std::to_string(e.body.maxParts));
  const int smallestBody = e.body.minParts + (e.body.initialPartsIncludeCore ? 0 : 1);
  if (e.body.constraints.maxParts > 0 && smallestBody > e.body.constraints.maxParts)
    add(out, source, "/body/minParts",
        std::string(e.body.initialPartsIncludeCore ? "" : "with the core, ") +
            "exceeds the part limit /body/constraints/maxParts (" +
            std::to_string(e.body.constraints.maxParts) + ")");
  if (auto why = sim::timeProblem(e.sim)) add(out, source, "/sim/" + why->first, why->second);
  if (e.learning.enabled) {
    if (auto why = learning::episodeLengthProblem(e.learning, e.sim))
      add(out, source, "/learning/episodeSeconds", *why);
  }
  if (e.fitness.cellSize > 0.0) {
    // The goal's reachability (and A* fitness) plans on a grid of these cells over the arena.
    const double cells =
        std::ceil(e.arena.sizeX / e.fitness.cellSize) * std::ceil(e.arena.sizeY / e.fitness.cellSize);
    constexpr double kMaxGridCells = 1e7;
    if (!(cells <= kMaxGridCells))
      add(out, source, "/fitness/cellSize",
          "cells of " + formatNumber(e.fitness.cellSize) + " m over the " + formatNumber(e.arena.sizeX) +
              " x " + formatNumber(e.arena.sizeY) + " m arena would make " + formatNumber(cells) +
              " grid cells (at most " + formatNumber(kMaxGridCells) + ")");
  }
  if (!fitness::fitnessRegistry().contains(e.fitness.name))
    add(out, source, "/fitness/name", fitness::fitnessRegistry().unknown(e.fitness.name));
  if (e.learning.enabled && !learning::rewardRegistry().contains(e.learning.reward))
    add(out, source, "/learning/reward", learning::rewardRegistry().unknown(e.learning.reward));
}

}  // namespace

namespace detail {
// experiment.cpp's first-problem checks.
std::vector<FieldError> parameterProblems(const Experiment& e, const std::string& source) {
  std::vector<FieldError> out;
  rangeProblems(e, toJson(e), source, out);
  crossFieldProblems(e, source, out);
  return out;
}
}  // namespace detail

std::vector<FieldError> experimentProblems(const Json& j, const std::string& source,
                                           const std::filesystem::path& baseDir,
                                           std::optional<Experiment>* decoded) {
  std::vector<FieldError> out;
  // What the table can check in the JSON itself, all at once; the bad values give way to the defaults so
  // that the rest can be decoded and checked too.
  Json fixed = j;
  const auto enabled = Json::json_pointer("/learning/enabled");
  const bool learningOn = j.contains(enabled) && j.at(enabled).is_boolean() && j.at(enabled).get<bool>();
  for (const Parameter& p : experimentParameters()) {
    const auto ptr = Json::json_pointer(p.pointer);
    if (!j.contains(ptr)) continue;
    const Json& v = j.at(ptr);
    std::string why;
    if (isNumeric(p)) {
      if (!v.is_number())
        why = "expected a number, got " + v.dump();
      else if (!(p.group == "learning" && !learningOn))
        why = rangeProblem(p, v.get<double>());
    } else if (p.kind == ParameterKind::Choice && !p.choices.empty()) {
      const std::string word = v.is_string() ? v.get<std::string>() : v.dump();
      if (std::find(p.choices.begin(), p.choices.end(), word) == p.choices.end()) {
        std::string known;
        for (const auto& c : p.choices) known += (known.empty() ? "" : ", ") + c;
        why = "unknown value \"" + word + "\" (known: " + known + ")";
      }
    }
    if (why.empty()) continue;
    add(out, source, p.pointer, why);
    fixed[ptr] = p.defaultValue();
  }
  try {
    Experiment e = detail::decodeExperiment(JsonCursor(fixed, source), baseDir);
    for (FieldError& f : experimentProblems(e)) add(out, source, f.path(), f.reason());
    if (decoded) *decoded = std::move(e);
  } catch (const FieldError& f) {
    add(out, source, f.path(), f.reason());
  } catch (const Error& f) {
    add(out, source, "", f.what());
  }
  return out;
}

}  // namespace recolab::evolution
