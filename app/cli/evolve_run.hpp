// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared by `recolab-cli evolve` and `recolab-cli resume`: runs an evolver on a run database with a progress
// display, and turns SIGINT/SIGTERM into a clean stop (the database stays at the last complete generation).

#include <string>

#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {

/// Turns SIGINT and SIGTERM into `control.stop` while it lives (one at a time), then restores the defaults.
class StopOnSignals {
 public:
  explicit StopOnSignals(evolution::RunControl& control);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
};

/// "42s", "3m05s", "2h07m"; "?" for a negative or unknown time.
std::string formatDuration(double seconds);

/// Runs generations until `untilGeneration` is complete. Returns the exit code: 0 when finished, 130 when
/// stopped by a signal (after printing how to resume).
int runEvolution(evolution::RunStore& store, const std::string& executor, int threads, int untilGeneration);

}  // namespace recolab::cli
