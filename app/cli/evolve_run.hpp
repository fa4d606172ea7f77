// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared by `recolab-cli evolve` and `recolab-cli resume`: runs an evolver on a run database with a progress
// display, and turns SIGINT/SIGTERM into a clean stop (the database stays at the last complete generation).

#include <string>

#include "progress.hpp"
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

/// The "start" and "done" events of --progress json for a run (docs/analysis.md).
Json evolutionStartEvent(const std::string& command, const evolution::RunStore& store, int untilGeneration);
Json evolutionDoneEvent(const evolution::RunStore& store, bool finished);

/// Runs generations until `untilGeneration` is complete, reporting progress as `progress` says
/// (`command`, "evolve" or "resume", names it in the JSON events). Returns the exit code: 0 when finished,
/// 130 when stopped by a signal (after printing how to resume).
int runEvolution(evolution::RunStore& store, const std::string& executor, int threads, int untilGeneration,
                 ProgressMode progress, const std::string& command);

}  // namespace recolab::cli
