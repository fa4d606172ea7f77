// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/common/range.hpp"

#include <cmath>

#include "recolab/common/text.hpp"

namespace recolab {

namespace {

constexpr double kIntMax = std::numeric_limits<int>::max();

// Whole numbers in full, others as messages quote them.
std::string bound(double b, bool integer) {
  if (integer || (b == std::floor(b) && std::abs(b) < 1e15)) return std::to_string(static_cast<long long>(b));
  return formatNumber(b);
}

}  // namespace

bool ValueRange::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo = minOpen ? v > min : v >= min;
  const bool hi = maxOpen ? v < max : v <= max;
  return lo && hi;
}

bool ValueRange::bounded(bool integer) const {
  return std::isfinite(max) && !(integer && max >= kIntMax);
}

std::string ValueRange::text(bool integer) const {
  const bool low = std::isfinite(min), high = bounded(integer);
  if (low && high)
    return (minOpen ? "(" : "[") + bound(min, integer) + ", " + bound(max, integer) + (maxOpen ? ")" : "]");
  if (low) return (minOpen ? "> " : "≥ ") + bound(min, integer);
  if (high) return (maxOpen ? "< " : "≤ ") + bound(max, integer);
  return "";
}

std::string ValueRange::problem(double v, bool integer, std::string_view unit) const {
  if (contains(v)) return "";
  const std::string in = unit.empty() ? "" : " " + std::string(unit);
  // A whole number in full, unless it is beyond what a long long holds (a cast would be undefined).
  const bool whole = integer && std::abs(v) < 9e18;
  const std::string got = ", got " + (whole ? std::to_string(static_cast<long long>(v)) : formatNumber(v));
  const bool low = std::isfinite(min), high = bounded(integer);
  if (low && high) return "must be in " + text(integer) + in + got;
  // A whole-number field's own type is its top (an int: 2147483647), which the range does not write.
  if (std::isfinite(max) && v > max) return "must be at most " + bound(max, integer) + in + got;
  if (low) return (minOpen ? "must be greater than " : "must be at least ") + bound(min, integer) + in + got;
  if (high) return (maxOpen ? "must be less than " : "must be at most ") + bound(max, integer) + in + got;
  return "must be a number" + got;  // NaN
}

}  // namespace recolab
