// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli resume: continues a run database from its last complete generation (after a crash, a kill or
// a clean stop), with results identical to an uninterrupted run.

#include <iostream>

#include "cli.hpp"
#include "evolve_run.hpp"

namespace recolab::cli {
namespace {

const char* kResumeUsage =
    "usage: recolab-cli resume RUN.db [--generations N] [--threads N] [--executor threads|mpi]\n"
    "                          [--progress auto|bar|lines|json|none]\n"
    "\n"
    "Continues the run in RUN.db from its last complete generation. The experiment, the population and the\n"
    "RNG state come from the database, so the continued run is identical to one never interrupted, whatever\n"
    "the thread count.\n"
    "\n"
    "  --generations N   run until generation N is complete (default: the experiment's generations;\n"
    "                    a larger N extends a finished run)\n"
    "  --threads N       evaluation threads (0 = all cores; default 0)\n"
    "  --executor E      threads | mpi (default threads)\n"
    "  --eval-timeout S  with mpi: a worker silent for S s is declared lost (default 60)\n"
    "  --progress MODE   auto (default: a bar on a terminal, else one line per generation), bar, lines,\n"
    "                    json (JSON Lines on stderr, as evolve's; docs/analysis.md) or none\n";

int runResume(Args& args) {
  const auto generations = args.integerIn("--generations", 0, kMaxCliGenerations);
  const long long threads = args.integerIn("--threads", 0, kMaxCliThreads).value_or(0);
  const std::string executor = args.string("--executor", "threads");
  const ProgressMode progress = progressOption(args, stdoutIsTerminal());
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one run database");

  evolution::RunStore store = evolution::RunStore::open(pos[0]);
  const evolution::Experiment e = store.experiment();
  if (const std::string notice = store.physicsNotice(); !notice.empty())
    std::cerr << "warning: " << notice << "\n";
  if (const std::string note = store.physicsNote(); !note.empty()) std::cerr << "note: " << note << "\n";
  const int until = generations ? static_cast<int>(*generations) : e.ea.generations;
  const int last = store.state().generation;
  if (last >= until) {
    ProgressReporter reporter(progress, stdout);
    reporter.event(evolutionStartEvent("resume", store, until));
    reporter.event(evolutionDoneEvent(store, true));
    std::cout << pos[0] << ": generation " << last << " is already complete (target " << until
              << "); nothing to do. Use --generations N to extend the run.\n";
    return 0;
  }
  std::cout << "resuming '" << e.name << "' after generation " << last << " up to generation " << until
            << "\n";
  return runEvolution(store, executor, static_cast<int>(threads), until, progress, "resume");
}

const bool kResumeRegistered =
    registerCommand({"resume", "continue a run database after a stop or crash", kResumeUsage, runResume});

}  // namespace
}  // namespace recolab::cli
