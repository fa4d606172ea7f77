// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file A study: a base experiment, a matrix of factors and a list of seeds; every combination of one level
/// per factor (a cell) is run once per seed. The study file format and the study directory are described in
/// docs/studies.md; this header holds the value type, its JSON and the expansion into runs.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "recolab/common/json.hpp"
#include "recolab/evolution/experiment.hpp"

namespace recolab::evolution {

struct Parameter;  // parameters.hpp

/// One level of a factor: its label (part of cell and file names) and the experiment fields it sets, as
/// (JSON pointer, value) pairs in the order given.
struct StudyLevel {
  std::string label;
  std::vector<std::pair<std::string, Json>> set;
  bool operator==(const StudyLevel&) const = default;
};

struct StudyFactor {
  std::string name;
  std::string pointer;  ///< the field a level's "value" sets; empty when every level uses "set"
  std::vector<StudyLevel> levels;
  bool operator==(const StudyFactor&) const = default;
};

/// One field a study's "budget" may set: its key there and the experiment field it sets. The field's entry
/// in the parameter table (parameters.hpp) gives its kind, range, unit and meaning, so a budget value is
/// read, checked and documented as that field is.
struct StudyBudgetField {
  std::string_view key;      ///< "generations"
  std::string_view pointer;  ///< "/ea/generations"
  /// The parameter table's entry of the field it sets (a number with a range; std::logic_error if the
  /// table has none, which the study tests catch).
  const Parameter& parameter() const;
};
/// The budget's fields, the one home of which keys a budget has and what each sets.
const std::vector<StudyBudgetField>& studyBudgetFields();

/// Study-wide overrides of the base experiment (applied before the factors): the budget fields given, as
/// (key, value) in studyBudgetFields() order, each value checked against its experiment field's range.
struct StudyBudget {
  std::vector<std::pair<std::string, Json>> values;
  /// The value of budget field `key`, or nullptr when the study does not set it.
  const Json* find(std::string_view key) const;
  bool operator==(const StudyBudget&) const = default;
};

/// The budget's fields as a Markdown table (key, the field it sets, unit, range, meaning), generated from
/// studyBudgetFields() and the parameter table; docs/studies.md holds it and a test checks that it matches.
std::string studyBudgetReference();

struct Study {
  std::string name = "study";
  std::string description;
  std::string basePreset;                ///< a shipped preset, or
  std::filesystem::path baseExperiment;  ///< an experiment file (as written in the study file)
  StudyBudget budget;
  std::vector<std::uint64_t> seeds;
  std::vector<StudyFactor> factors;
  Json published;                         ///< null, or {"source", "note", "cells": {CELL: {metric: value}}}
  std::filesystem::path baseDir;          ///< resolves baseExperiment (not stored)
  bool operator==(const Study& o) const;  ///< all but baseDir
};

/// The metrics a study's "published" block may give per cell (docs/studies.md).
const std::vector<std::string>& publishedMetricNames();

/// One run of a study: a cell and a seed, with the experiment it runs.
struct StudyRun {
  std::string cell;                                         ///< levels' labels joined by '-' ("astar-A")
  std::vector<std::pair<std::string, std::string>> levels;  ///< (factor name, level label)
  std::uint64_t seed = 0;
  std::string id;         ///< CELL-sSEED
  Experiment experiment;  ///< validated (validateExperiment)
  /// The "sim" object of the run's experiment as the study gives it (the base file, budget and levels;
  /// fields it does not name are absent): what sim::applyRevision keeps when the study continues at an
  /// earlier physics revision.
  Json sim = Json::object();
};

Json toJson(const Study& s);
/// Decodes and checks a study (labels, seeds and published cells); FieldError names the field.
Study studyFromJson(const JsonCursor& c, const std::filesystem::path& baseDir = {});
Study loadStudy(const std::filesystem::path& file);

/// The cells' names in study order (the first factor varies slowest).
std::vector<std::string> studyCells(const Study& s);

/// Every run, cell by cell, seed by seed. Each experiment is the base, then the budget, then each level's
/// fields in factor order, then the seed, read and validated as an experiment file is: a bad field is an
/// Error naming the study file, the cell and the field.
std::vector<StudyRun> expandStudy(const Study& s, const std::string& source);

/// Evaluations a run of `e` makes: the initial population and λ children per generation.
long long plannedEvaluations(const Experiment& e);

/// The first field (JSON pointer) where two experiments differ, ignoring /ea/generations (a study's budget
/// may grow) and the arena's description (its words may be mended), or "" when they are the same run.
std::string firstExperimentDifference(const Experiment& a, const Experiment& b);

}  // namespace recolab::evolution
