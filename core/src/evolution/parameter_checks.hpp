// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parameters' own checks, shared by experiment.cpp (first problem thrown while decoding) and
// parameters.cpp (every problem listed).

#include <filesystem>
#include <string>
#include <vector>

#include "recolab/common/error.hpp"
#include "recolab/evolution/experiment.hpp"

namespace recolab::evolution::detail {

/// Values outside the parameter table's ranges and the checks between fields, in the table's order, at
/// most one per field. Not the goal or the seed robots (experimentProblems adds those).
std::vector<FieldError> parameterProblems(const Experiment& e, const std::string& source);

/// experimentFromJson without parameterProblems: the file decoded, each value of the right type and each
/// section's own checks passed.
Experiment decodeExperiment(const JsonCursor& c, const std::filesystem::path& baseDir);

}  // namespace recolab::evolution::detail
