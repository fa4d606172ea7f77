// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The command-line framework: a registry of subcommands (recolab/common/registry.hpp) and a small argument
// parser that reports misuse clearly ("recolab-cli simulate: --seconds: expected a number, got 'abc'").
// Add a command in its own app/cli/cmd_<name>.cpp:
//
//   const bool kNameRegistered = registerCommand({"name", "one line for the overview", kNameUsage, runName});
//
// named after the command (kBestUsage, kBestRegistered in cmd_best.cpp): the static analysis checks the
// directory's files as one translation unit (tests/lint/clang-tidy.sh), so no two of them may give a
// name in their anonymous namespaces twice.
// Commands register themselves from a static initialiser: their objects are linked straight into
// recolab-cli, so none is dropped, and the table is built on first use and kept in name order.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recolab/common/range.hpp"
#include "recolab/common/registry.hpp"
#include "recolab/sim/config.hpp"

namespace recolab::cli {

/// Thrown for misuse of a command (bad or missing arguments): printed with the command's usage, exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// With the usage to print after the message instead of the command's (a benchmark's own options).
  UsageError(const std::string& what, std::string usage)
      : std::runtime_error(what), usage_(std::move(usage)) {}
  /// The usage to print, or empty for the command's.
  const std::string& usage() const { return usage_; }

 private:
  std::string usage_;
};

/// Parsed arguments of one subcommand. Declare what you accept, then read values.
class Args {
 public:
  Args(std::string command, std::vector<std::string> argv);

  /// Declares and reads "--name VALUE" (also "--name=VALUE"). `shortName` like "-o" is optional.
  std::optional<std::string> option(const std::string& name, const std::string& shortName = "");
  /// Declares and reads a boolean "--name".
  bool flag(const std::string& name, const std::string& shortName = "");
  /// Typed options with defaults; a value that does not parse (or a number that is not finite: nan, inf)
  /// is a UsageError naming the option.
  double number(const std::string& name, double fallback);
  /// A number option (`fallback` when absent) that, given, must lie in [lo, hi] ((lo, hi] when `lowOpen`),
  /// or is a UsageError naming the option, the range and the value.
  double numberIn(const std::string& name, double fallback, double lo, double hi, bool lowOpen = false);
  long long integer(const std::string& name, long long fallback);
  /// An integer option that may be absent (nullopt); given, it must lie in [lo, hi] or is a UsageError
  /// naming the option, the range and the value.
  std::optional<long long> integerIn(const std::string& name, long long lo, long long hi);
  std::string string(const std::string& name, const std::string& fallback);
  /// Positional arguments (after all options are declared and read).
  std::vector<std::string> positionals();
  /// Call after reading everything: unknown options are a UsageError.
  void finish();

  const std::string& command() const { return command_; }

 private:
  std::string command_;
  std::vector<std::string> argv_;
  std::vector<bool> used_;
};

struct Command {
  std::string name;
  std::string summary;  ///< one line for the overview
  std::string usage;    ///< full --help text
  std::function<int(Args&)> run;
  /// Builds the --help text when it is first needed, instead of `usage`: for help that comes from tables
  /// (fieldHelp) which are complete only once every static initialiser has run.
  std::function<std::string()> makeUsage = {};
  std::string help() const { return makeUsage ? makeUsage() : usage; }
};

/// Registers a command (called from a static initialiser in each cmd_*.cpp).
bool registerCommand(Command command);
/// Every command, in name order (the overview, `help`, the completion script).
const Registry<Command>& commands();

/// Parses a whole text as a finite number / an integer; UsageError naming `option` on failure.
double parseNumber(const std::string& option, const std::string& text);
long long parseInteger(const std::string& option, const std::string& text);
/// Parses "a,b" as two finite numbers; UsageError on failure.
std::pair<double, double> parsePair(const std::string& option, const std::string& text);
/// Reads "--engine recolab|bullet" (default recolab; "robot", the name before 0.9.0, is read too): the
/// physics engine (sim::Engine).
sim::Engine engineOption(Args& args);
/// The --engine line of a command's --help.
inline constexpr const char* kEngineHelp =
    "  --engine E           physics engine: recolab (ReCoLab's own, default) or bullet (the reference)\n";
/// Parses "MIN:MAX" (or "N", meaning N:N) integers in [0, 1000000].
std::pair<int, int> parseRange(const std::string& option, const std::string& text);

/// The largest --generations / --generation and --episodes the commands accept.
inline constexpr long long kMaxCliGenerations = 1'000'000;
inline constexpr long long kMaxCliEpisodes = 100'000'000;

/// The largest --threads the commands accept.
inline constexpr long long kMaxCliThreads = 4096;

/// True if stdout (stderr) is a terminal (progress bars) — false in tests and pipes.
bool stdoutIsTerminal();
bool stderrIsTerminal();

}  // namespace recolab::cli
