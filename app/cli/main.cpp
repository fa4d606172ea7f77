// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli: entry point; dispatches to the registered subcommands.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "bench.hpp"
#include "cli.hpp"
#include "mpi_support.hpp"
#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/common/paths.hpp"

namespace recolab::cli {

namespace {

Registry<Command>& commandRegistry() {
  static Registry<Command> r("command", {}, RegistryOrder::ByName);
  return r;
}

bool startsWith(const std::string& s, const std::string& p) {
  return s.rfind(p, 0) == 0;
}

void printOverview(std::ostream& out) {
  out << "usage: recolab-cli <command> [options]\n\n"
         "ReCoLab "
      << version() << ": co-evolution of modular robot bodies and brains.\n\ncommands:\n";
  // Names and summaries in two columns at least two spaces apart (packaging/manpage.py reads them so).
  const std::vector<Command> all = commandRegistry().entries();
  std::size_t width = 0;
  for (const auto& c : all) width = std::max(width, c.name.size());
  for (const auto& c : all)
    out << "  " << c.name << std::string(width + 2 - c.name.size(), ' ') << c.summary << "\n";
  out << "\n'recolab-cli <command> --help' or 'recolab-cli help <command>' describes one command.\n"
         "'recolab-cli --version' prints the version.\nEvery command takes --lenient: unknown keys in the "
         "robot, arena, experiment and settings "
         "files it reads\nare then warnings on stderr instead of errors.\n";
}

}  // namespace

bool registerCommand(Command command) {
  return commandRegistry().add(std::move(command));
}

const Registry<Command>& commands() {
  return commandRegistry();
}

Args::Args(std::string command, std::vector<std::string> argv)
    : command_(std::move(command)), argv_(std::move(argv)), used_(argv_.size(), false) {}

std::optional<std::string> Args::option(const std::string& name, const std::string& shortName) {
  std::optional<std::string> value;
  for (std::size_t i = 0; i < argv_.size(); ++i) {
    if (used_[i]) continue;
    const std::string& a = argv_[i];
    if (a == name || (!shortName.empty() && a == shortName)) {
      if (i + 1 >= argv_.size()) throw UsageError(name + ": needs a value");
      used_[i] = used_[i + 1] = true;
      value = argv_[i + 1];
      ++i;
    } else if (startsWith(a, name + "=")) {
      used_[i] = true;
      value = a.substr(name.size() + 1);
    }
  }
  return value;
}

bool Args::flag(const std::string& name, const std::string& shortName) {
  bool found = false;
  for (std::size_t i = 0; i < argv_.size(); ++i) {
    if (!used_[i] && (argv_[i] == name || (!shortName.empty() && argv_[i] == shortName))) {
      used_[i] = true;
      found = true;
    }
  }
  return found;
}

double parseNumber(const std::string& name, const std::string& text) {
  try {
    std::size_t n = 0;
    const double d = std::stod(text, &n);
    if (n != text.size() || !std::isfinite(d)) throw std::invalid_argument("trailing");
    return d;
  } catch (const std::exception&) {
    throw UsageError(name + ": expected a finite number, got '" + text + "'");
  }
}

double Args::number(const std::string& name, double fallback) {
  const auto v = option(name);
  return v ? parseNumber(name, *v) : fallback;
}

double Args::numberIn(const std::string& name, double fallback, double lo, double hi, bool lowOpen) {
  const auto text = option(name);
  if (!text) return fallback;
  const double v = parseNumber(name, *text);
  if (const std::string why = ValueRange{lo, hi, lowOpen}.problem(v); !why.empty())
    throw UsageError(name + ": " + why);
  return v;
}

long long parseInteger(const std::string& name, const std::string& text) {
  try {
    std::size_t n = 0;
    const long long d = std::stoll(text, &n);
    if (n != text.size()) throw std::invalid_argument("trailing");
    return d;
  } catch (const std::exception&) {
    throw UsageError(name + ": expected an integer, got '" + text + "'");
  }
}

long long Args::integer(const std::string& name, long long fallback) {
  auto v = option(name);
  return v ? parseInteger(name, *v) : fallback;
}

std::optional<long long> Args::integerIn(const std::string& name, long long lo, long long hi) {
  const auto text = option(name);
  if (!text) return std::nullopt;
  const long long v = parseInteger(name, *text);
  if (v < lo || v > hi)
    throw UsageError(
        name + ": " +
        ValueRange{static_cast<double>(lo), static_cast<double>(hi)}.problem(static_cast<double>(v), true));
  return v;
}

std::string Args::string(const std::string& name, const std::string& fallback) {
  auto v = option(name);
  return v ? *v : fallback;
}

std::vector<std::string> Args::positionals() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < argv_.size(); ++i) {
    if (used_[i]) continue;
    if (startsWith(argv_[i], "-") && argv_[i] != "-") continue;  // left for finish() to report
    used_[i] = true;
    out.push_back(argv_[i]);
  }
  return out;
}

void Args::finish() {
  for (std::size_t i = 0; i < argv_.size(); ++i) {
    if (!used_[i]) {
      throw UsageError(startsWith(argv_[i], "-") ? "unknown option '" + argv_[i] + "'"
                                                 : "unexpected argument '" + argv_[i] + "'");
    }
  }
}

std::pair<double, double> parsePair(const std::string& option, const std::string& text) {
  auto comma = text.find(',');
  if (comma == std::string::npos) throw UsageError(option + ": expected X,Y, got '" + text + "'");
  try {
    return {parseNumber(option, text.substr(0, comma)), parseNumber(option, text.substr(comma + 1))};
  } catch (const UsageError&) {
    throw UsageError(option + ": expected two finite numbers X,Y, got '" + text + "'");
  }
}

sim::Engine engineOption(Args& args) {
  const std::string name = args.string("--engine", std::string(sim::engineName(sim::SimConfig{}.engine)));
  if (auto e = sim::engineFromName(name)) return *e;
  throw UsageError("--engine: must be " + wordList(sim::kEngineWords) + ", got '" + name + "'");
}

std::pair<int, int> parseRange(const std::string& option, const std::string& text) {
  const auto colon = text.find(':');
  const auto part = [&](const std::string& t) {
    long long v = 0;
    try {
      v = parseInteger(option, t);
    } catch (const UsageError&) {
      throw UsageError(option + ": expected MIN:MAX, got '" + text + "'");
    }
    if (v < 0 || v > 1'000'000)
      throw UsageError(option + ": must be in [0, 1000000], got " + std::to_string(v) + " in '" + text + "'");
    return static_cast<int>(v);
  };
  if (colon == std::string::npos) {
    const int v = part(text);
    return {v, v};
  }
  const int lo = part(text.substr(0, colon)), hi = part(text.substr(colon + 1));
  if (lo > hi) throw UsageError(option + ": MIN must not exceed MAX in '" + text + "'");
  return {lo, hi};
}

bool stdoutIsTerminal() {
  return isatty(STDOUT_FILENO) != 0;
}

bool stderrIsTerminal() {
  return isatty(STDERR_FILENO) != 0;
}

}  // namespace recolab::cli

int main(int argc, char** argv) {
  using namespace recolab::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printOverview(std::cerr);
    return 2;
  }
  const std::string name = args.front();
  // `help CMD` is `CMD --help` (`help bench TARGET` is `bench TARGET --help`).
  if (name == "help" && args.size() >= 2) {
    const auto cmd = commands().find(args[1]);
    if (!cmd) {
      std::cerr << "recolab-cli help: unknown command '" << args[1] << "'\n\n";
      printOverview(std::cerr);
      return 2;
    }
    if (args[1] == "bench" && args.size() >= 3) {
      if (const auto benchmark = benchmarks().find(args[2])) {
        std::cout << benchmark->usage;
        return 0;
      }
    }
    std::cout << cmd->help();
    return 0;
  }
  if (name == "--help" || name == "-h" || name == "help") {
    printOverview(std::cout);
    return 0;
  }
  if (name == "--version" || name == "version") {
    std::cout << "recolab-cli " << recolab::version() << "\n";
    return 0;
  }
  const auto found = commands().find(name);
  if (!found) {
    std::cerr << "recolab-cli: unknown command '" << name << "'\n\n";
    printOverview(std::cerr);
    return 2;
  }
  const Command& cmd = *found;
  args.erase(args.begin());
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      // `bench TARGET --help` describes that benchmark.
      if (name == "bench" && !args.empty()) {
        if (const auto benchmark = benchmarks().find(args.front())) {
          std::cout << benchmark->usage;
          return 0;
        }
      }
      std::cout << cmd.help();
      return 0;
    }
  }
  // --lenient, accepted by every command: unknown keys in input files are warnings instead of errors.
  if (auto l = std::find(args.begin(), args.end(), std::string("--lenient")); l != args.end()) {
    recolab::setLenientInputs(true);
    args.erase(l);
  }
  // Whatever way the command ends, MPI workers are released (they would otherwise wait forever).
  struct MpiGuard {
    ~MpiGuard() { stopMpi(); }
  } mpiGuard;
  try {
    if (auto workerExit = startMpiIfRequested(name, args, &argc, &argv)) return *workerExit;
    Args parsed(name, args);
    return cmd.run(parsed);
  } catch (const UsageError& e) {
    std::cerr << "recolab-cli " << name << ": " << e.what() << "\n\n"
              << (e.usage().empty() ? cmd.help() : e.usage());
    return 2;
  } catch (const recolab::Error& e) {
    std::cerr << "recolab-cli " << name << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "recolab-cli " << name << ": internal error: " << e.what() << "\n";
    return 3;
  }
}
