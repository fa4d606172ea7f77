// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli best: the best robot of a run (rank 0 of the last complete generation, or of a given one).

#include <iostream>

#include "cli.hpp"
#include "recolab/body/body.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {
namespace {

const char* kBestUsage =
    "usage: recolab-cli best RUN.db [--generation G] [-o ROBOT.json] [--robogen] [--json]\n"
    "\n"
    "Prints the best robot of the last complete generation (or of generation G): id, birth generation,\n"
    "parents, fitness and its terms, parts, validity.\n"
    "\n"
    "  --generation G     a generation other than the last\n"
    "  -o, --output FILE  write the robot (ReCoLab robot JSON; with --robogen, RoboGen's format)\n"
    "  --json             print the summary as one JSON object\n";

int runBest(Args& args) {
  const auto generation = args.integerIn("--generation", 0, kMaxCliGenerations);
  const auto output = args.option("--output", "-o");
  const bool robogen = args.flag("--robogen");
  const bool json = args.flag("--json");
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one run database");
  if (robogen && !output) throw UsageError("--robogen needs -o FILE");

  const evolution::RunStore store = evolution::RunStore::open(pos[0], true);
  const int last = store.state().generation;
  if (last < 0) throw Error(pos[0] + ": no generation has completed yet");
  const int g = generation ? static_cast<int>(*generation) : last;
  if (g > last)
    throw Error(pos[0] + ": generation " + std::to_string(g) + " is not complete (last is " +
                std::to_string(last) + ")");
  const auto population = store.population(g);
  if (population.empty()) throw Error(pos[0] + ": generation " + std::to_string(g) + " has no population");
  const auto& best = population.front();
  const auto& p = best.robot.provenance;
  const auto st = body::stats(best.robot.body);

  if (json) {
    Json j = {{"id", p.id},
              {"generation", g},
              {"born", p.generation},
              {"parents", p.parents},
              {"operators", p.operators},
              {"fitness", best.result.score.fitness},
              {"terms", evolution::termsToJson(best.result.score.terms)},
              {"reachedGoal", best.result.score.reachedGoal},
              {"valid", best.result.valid},
              {"parts", st.parts},
              {"motors", st.motors},
              {"sensors", st.sensors}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "best robot of generation " << g << ": id " << p.id << " (born in generation "
              << p.generation << ", " << p.origin;
    if (!p.parents.empty()) {
      std::cout << " of";
      for (auto q : p.parents) std::cout << " " << q;
    }
    std::cout << ")\n  fitness " << best.result.score.fitness
              << (best.result.score.reachedGoal ? " (goal reached)" : "") << "\n";
    for (const auto& [name, value] : best.result.score.terms)
      std::cout << "  " << name << " " << value << "\n";
    std::cout << "  parts " << st.parts << ", motors " << st.motors << ", sensors " << st.sensors << "\n";
    if (!best.result.valid) std::cout << "  invalid: " << best.result.invalidReason << "\n";
  }
  if (output) {
    if (robogen)
      robot::saveRobogenRobot(*output, best.robot);
    else
      robot::saveRobot(*output, best.robot);
    if (!json) std::cout << "wrote " << *output << "\n";
  }
  return 0;
}

const bool kBestRegistered =
    registerCommand({"best", "print or save the best robot of a run", kBestUsage, runBest});

}  // namespace
}  // namespace recolab::cli
