// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli stats: per-generation statistics of a run database as a table, CSV or JSON.

#include <cstdio>
#include <iostream>

#include "cli.hpp"
#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"
#include "run_output.hpp"

namespace recolab::cli {
namespace {

const char* kStatsUsage =
    "usage: recolab-cli stats RUN.db [--csv | --json]\n"
    "\n"
    "Per-generation statistics: best, mean, standard deviation and worst fitness of the population,\n"
    "diversity (fraction of distinct body shapes), inbreeding coefficient dF = 1 - (1 - 1/2N)^t (Eq. 6.1,\n"
    "N = mu, t = generation), robots evaluated, of which invalid, and the wall-clock seconds (the only\n"
    "column that differs between identical runs).\n"
    "\n"
    "  --csv   comma-separated with a header line, every number exact (as 'recolab-cli tables' writes\n"
    "          generations.csv)\n"
    "  --json  one JSON object: the run's status and last complete generation, and one object per\n"
    "          generation with the CSV's columns as keys\n";

int runStats(Args& args) {
  const bool csv = args.flag("--csv");
  const bool json = args.flag("--json");
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one run database");
  if (csv && json) throw UsageError("--csv and --json: choose one");
  const evolution::RunStore store = evolution::RunStore::open(pos[0], true);
  const auto stats = store.stats();
  if (json) {
    Json generations = Json::array();
    for (const auto& s : stats) generations.push_back(generationJson(s));
    const Json out{{"run", pos[0]},
                   {"status", store.meta("status").value_or("")},
                   {"lastComplete", store.state().generation},
                   {"physicsRevision", store.physicsRevision()},
                   {"generations", generations}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  if (csv) {
    CsvWriter out("");
    writeGenerationsCsv(out, stats);
    out.close();
    return 0;
  }
  const auto state = store.state();
  std::printf("%s: %zu generation(s), last complete %d, status %s\n", pos[0].c_str(), stats.size(),
              state.generation, store.meta("status").value_or("?").c_str());
  std::printf("%5s %10s %10s %10s %10s %9s %7s %5s %7s %8s\n", "gen", "best", "mean", "std", "worst",
              "diversity", "dF", "evals", "invalid", "seconds");
  for (const auto& s : stats)
    std::printf("%5d %10.4f %10.4f %10.4f %10.4f %9.3f %7.3f %5d %7d %8.1f\n", s.generation, s.best, s.mean,
                s.stddev, s.worst, s.diversity, s.inbreeding, s.evaluations, s.invalid, s.seconds);
  return 0;
}

const bool kStatsRegistered =
    registerCommand({"stats", "per-generation statistics of a run", kStatsUsage, runStats});

}  // namespace
}  // namespace recolab::cli
