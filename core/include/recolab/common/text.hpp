// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Numbers in text: how messages quote a value and how reports print a column.

#include <iomanip>
#include <sstream>
#include <string>

namespace recolab {

/// `v` as a stream writes it by default (six significant digits): how error messages quote a value.
inline std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// `v` with `digits` digits after the decimal point, as tables and reports print it.
inline std::string formatFixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace recolab
