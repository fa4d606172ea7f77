// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// `recolab-cli bench TARGET [options]`: a registry of benchmarks (recolab/common/registry.hpp), one per
// area (sim, evolve, learn, ...), kept in name order. Add one from any app/cli/*.cpp file:
//
//   const bool registered = registerBenchmark({"learn", "episodes/s of lifetime learning",
//                                              "usage: recolab-cli bench learn [--json]\n...",
//                                              runLearnBench});
//
// The benchmark receives the command's Args with the target name still among the positionals: read your
// options, then call finishBench(args), which consumes the target and rejects anything left over.

#include <functional>
#include <initializer_list>
#include <string>

#include "cli.hpp"
#include "field_options.hpp"

namespace recolab::cli {

struct Benchmark {
  std::string name;     ///< the TARGET word ("sim")
  std::string summary;  ///< one line for `bench list`
  std::string usage;    ///< its options, printed by `bench list` and on misuse
  std::function<int(Args&)> run;
};

/// Registers a benchmark (call from a static initialiser).
bool registerBenchmark(Benchmark benchmark);
/// Every benchmark, in name order.
const Registry<Benchmark>& benchmarks();

/// A benchmark's usage: `head` (the usage line and what it measures), each numeric option's --help line from
/// its NumberOption (meaning, unit, range, default: the one home of each, which also reads it), then `tail`
/// (the options that are not numbers, as "  --json           ...\n" lines).
std::string benchUsage(const std::string& head, std::initializer_list<const NumberOption*> options,
                       const std::string& tail);
/// --iterations N: the physics solver's iterations per step (bench sim, bench learn).
const NumberOption& solverIterationsOption();

/// Consumes the target positional and finishes argument parsing (UsageError on leftovers).
void finishBench(Args& args);

}  // namespace recolab::cli
