// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The range of a configuration value, as every field table states it (the experiment's parameters,
/// the arena file's numbers): which values it admits, how the tables, the workbench's hints and the docs
/// write it, and why a value outside it is refused.

#include <limits>
#include <string>
#include <string_view>

namespace recolab {

/// A numeric range; an open end excludes its bound, an infinite bound is no bound. For a whole-number
/// field, a maximum at or above the largest int is no bound either (the field's type limits it).
struct ValueRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minOpen = false, maxOpen = false;

  /// Never for NaN.
  bool contains(double v) const;
  /// Whether the range has a top (see above for whole numbers).
  bool bounded(bool integer = false) const;
  /// "[0, 1]", "(0, 3600]", "≥ 1", "> 0", "≤ 5", "< 5", or "" for any number; whole numbers in full
  /// (1000000, not 1e+06).
  std::string text(bool integer = false) const;
  /// Why `v` is refused, as a field error's reason: "must be greater than 0, got -1", "must be at least 1,
  /// got 0", "must be at most 5, got 6", "must be in [0, 10], got 12"; with a `unit`, "must be in (0, 50] m,
  /// got 60". Empty when `v` is inside.
  std::string problem(double v, bool integer = false, std::string_view unit = {}) const;
};

}  // namespace recolab
