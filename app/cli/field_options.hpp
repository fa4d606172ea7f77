// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Command-line options that set a field of the experiment (recolab/evolution/parameters.hpp): their --help
// line, default, range and choices come from the field's entry in the parameter table, the one home of
// those, so the command line says and checks what the experiment file, the workbench and
// docs/parameters.md say.

#include <string>

#include "cli.hpp"
#include "recolab/common/range.hpp"

namespace recolab::cli {

/// The --help line of option `flag` (with `metavar`) for the field at JSON pointer `pointer`: the table's
/// meaning, then its unit, range or choices and default, wrapped so that the text starts at `column`.
/// `prefix` goes before the meaning ("stochastic: "). `withDefault` false leaves the default out (an option
/// that overrides an experiment's value, whatever its default). Throws std::logic_error for a pointer not in
/// the table.
std::string fieldHelp(const std::string& flag, const std::string& metavar, const std::string& pointer,
                      int column, const std::string& prefix = "", bool withDefault = true);

/// The option's value, or the field's default when it is not given. A value that is not a number, or is
/// outside the field's range, is a UsageError naming the option, the range and the field.
double fieldNumber(Args& args, const std::string& flag, const std::string& pointer);
/// The same for an integer field (a fractional value is refused as not an integer).
long long fieldInteger(Args& args, const std::string& flag, const std::string& pointer);
/// The same for a field of choices: a word that is not one of them is a UsageError listing them.
std::string fieldChoice(Args& args, const std::string& flag, const std::string& pointer);

/// A numeric option that is not an experiment field (a benchmark's case count, its repeats), with its one
/// home: meaning, unit, range and default, from which its --help line and the check of a given value come,
/// as fieldHelp and fieldNumber do for an experiment field.
struct NumberOption {
  std::string flag = {};     ///< "--seconds"
  std::string metavar = {};  ///< "S"
  std::string meaning = {};  ///< "Simulated time of each evaluation." (one sentence)
  std::string unit = {};     ///< "s", or empty
  ValueRange range = {};
  double fallback = 0;  ///< the value when the option is not given
  bool integer = false;
  std::string defaultText = {};  ///< how --help states the default, when not as the number ("the preset's")

  /// The --help line, wrapped as fieldHelp's, the text starting at `column`.
  std::string help(int column) const;
  /// The value given, or `fallback`: a value that is not a number (an integer, if `integer`) or is outside
  /// the range is a UsageError naming the option and the range.
  double read(Args& args) const;
  long long readInteger(Args& args) const;
};

}  // namespace recolab::cli
