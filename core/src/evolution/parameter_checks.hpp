// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parameters' own checks (parameter_checks.cpp), shared by experiment.cpp (first problem thrown while
// decoding) and experimentProblems (every problem listed), and the integer fields' upper bound, shared by the
// table (parameters.cpp) and the checks.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "recolab/common/error.hpp"
#include "recolab/evolution/experiment.hpp"

namespace recolab::evolution::detail {

/// An integer field's largest value: its range's upper bound when it has no other.
inline constexpr double kIntMax = std::numeric_limits<int>::max();

/// Values outside the parameter table's ranges and the checks between fields, in the table's order, at
/// most one per field. Not the goal or the seed robots (experimentProblems adds those).
std::vector<FieldError> parameterProblems(const Experiment& e, const std::string& source);

/// experimentFromJson without parameterProblems: the file decoded, each value of the right type and each
/// section's own checks passed.
Experiment decodeExperiment(const JsonCursor& c, const std::filesystem::path& baseDir);

}  // namespace recolab::evolution::detail
