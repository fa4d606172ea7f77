// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Command-line options that set a field of the experiment (recolab/evolution/parameters.hpp): their --help
// line, default, range and choices come from the field's entry in the parameter table, the one home of
// those, so the command line says and checks what the experiment file, the workbench and
// docs/parameters.md say.

#include <string>

#include "cli.hpp"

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

}  // namespace recolab::cli
