// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli evolve: a new evolution run from an experiment file or a preset, written to a run database.
// Also holds the run loop shared with `resume` (progress display, clean stop on SIGINT/SIGTERM).

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "evolve_run.hpp"
#include "field_options.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/evolution/evolver.hpp"

namespace recolab::cli {

namespace {

// The run being steered by signals. std::atomic<bool> is lock-free, so storing to it is signal-safe.
evolution::RunControl* gControl = nullptr;

extern "C" void onStopSignal(int) {
  if (gControl) gControl->stop.store(true);
}

}  // namespace

StopOnSignals::StopOnSignals(evolution::RunControl& control) {
  gControl = &control;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

StopOnSignals::~StopOnSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  gControl = nullptr;
}

Json evolutionStartEvent(const std::string& command, const evolution::RunStore& store, int untilGeneration) {
  return {{"event", "start"},
          {"command", command},
          {"run", store.file().string()},
          {"from", store.state().generation},
          {"of", untilGeneration}};
}

Json evolutionDoneEvent(const evolution::RunStore& store, bool finished) {
  const int last = store.state().generation;
  const auto pop = last >= 0 ? store.population(last) : std::vector<evolution::StoredRobot>{};
  return {{"event", "done"},
          {"status", finished ? "finished" : "stopped"},
          {"lastComplete", last},
          {"bestId", pop.empty() ? Json() : Json(pop.front().robot.provenance.id)},
          {"best", pop.empty() ? Json() : Json(pop.front().result.score.fitness)}};
}

int runEvolution(evolution::RunStore& store, const std::string& executorName, int threads,
                 int untilGeneration, ProgressMode mode, const std::string& command) {
  auto executor = evolution::makeExecutor(executorName, threads);
  evolution::RunControl control;
  StopOnSignals signals(control);
  ProgressReporter progress(mode, stdout);
  const int startGeneration = store.state().generation;
  const int toDo = untilGeneration - startGeneration;
  int completed = 0;
  double lastBest = 0, lastMean = 0;
  progress.event(evolutionStartEvent(command, store, untilGeneration));

  evolution::RunCallbacks callbacks;
  callbacks.onGeneration = [&](const evolution::GenerationStats& s,
                               const std::vector<evolution::StoredRobot>&) {
    ++completed;
    lastBest = s.best;
    lastMean = s.mean;
    Json event = generationEvent(s, untilGeneration);
    event["etaSeconds"] = secondsOrNull(progress.eta(toDo > 0 ? static_cast<double>(completed) / toDo : 1.0));
    progress.event(std::move(event));
    char line[256];
    std::snprintf(line, sizeof line,
                  "generation %d/%d: best %.4f mean %.4f std %.4f worst %.4f diversity %.3f dF %.3f invalid "
                  "%d (%.1f s)",
                  s.generation, untilGeneration, s.best, s.mean, s.stddev, s.worst, s.diversity, s.inbreeding,
                  s.invalid, s.seconds);
    progress.line(line);
  };
  if (progress.bar()) {
    callbacks.onProgress = [&](int generation, int done, int total) {
      const double fraction = toDo > 0 ? (completed + static_cast<double>(done) / total) / toDo : 1.0;
      char text[256];
      std::snprintf(text, sizeof text, "gen %d/%d %s %d/%d best %.4f mean %.4f ETA %s", generation,
                    untilGeneration, progressBar(fraction).c_str(), done, total, lastBest, lastMean,
                    formatDuration(progress.eta(fraction)).c_str());
      progress.status(text);
    };
  }

  store.setMeta("status", "running");
  store.setMeta("executor", executor->name());
  evolution::Evolver evolver(store, *executor);
  const int last = evolver.run(untilGeneration, &control, callbacks);
  progress.clear();
  const bool finished = last >= untilGeneration;
  store.setMeta("status", finished ? "finished" : "stopped");
  progress.event(evolutionDoneEvent(store, finished));
  if (!finished) {
    std::cerr << (last < 0 ? std::string("stopped before the initial population was complete")
                           : "stopped after generation " + std::to_string(last))
              << " (an unfinished generation is discarded); continue with:\n"
              << "  recolab-cli resume " << store.file().string() << "\n";
    return 130;
  }
  if (const auto pop = store.population(last); !pop.empty()) {
    std::cout << "finished generation " << last << " in " << formatDuration(progress.elapsed())
              << "; best robot " << pop.front().robot.provenance.id << " fitness "
              << pop.front().result.score.fitness << " (" << store.file().string() << ")\n";
  }
  return 0;
}

namespace {

// The lines of the options that set experiment fields come from the parameter table (field_options.hpp).
std::string evolveUsage() {
  constexpr int kColumn = 23;
  return std::string(
             "usage: recolab-cli evolve EXPERIMENT.json | --preset NAME [options] -o RUN.db\n"
             "\n"
             "Runs evolution (SPEC section 4) and writes every robot, generation and the RNG state to a run "
             "database,\n"
             "one transaction per generation. Ctrl-C (SIGINT) or SIGTERM stops cleanly at the last complete\n"
             "generation; 'recolab-cli resume RUN.db' continues it with identical results.\n"
             "\n"
             "options (override the experiment):\n"
             "  --preset NAME        start from a shipped preset (default, ch3, ch4, ch5) instead of a file\n"
             "  --arena A            arena file or shipped name (open, thesis-obstacles, maze)\n"
             "  --goal G             goal name in the arena (A, B, C) or X,Y in metres\n") +
         fieldHelp("--fitness", "F", "/fitness/name", kColumn, "", false) +
         fieldHelp("--seed", "S", "/seed", kColumn, "", false) +
         "  --generations N      generations after the initial population\n"
         "  --learning           enable lifetime learning (ReCoAl)\n"
         "  --no-learning        disable it (the 'standard EA' counterpart of a ReCoAl preset such as "
         "ch5)\n" +
         fieldHelp("--episodes", "N", "/learning/episodes", kColumn, "", false) +
         std::string(
             "  --threads N          evaluation threads (0 = all cores; default 0)\n"
             "  --executor E         threads | mpi (default threads)\n"
             "  --eval-timeout S     with mpi: a worker silent for S s is declared lost (default 60)\n"
             "  -o, --output RUN.db  the run database to create\n"
             "  --force              overwrite RUN.db if it exists\n"
             "  --progress MODE      auto (default: a bar on a terminal, else one line per generation), bar, "
             "lines,\n"
             "                       json (JSON Lines on stderr: start, one generation event per generation "
             "with\n"
             "                       the stats --json fields, done; docs/analysis.md) or none\n"
             "\n"
             "The experiment is validated before any work starts (mu >= 1, probabilities in [0,1], the goal "
             "exists,\n"
             "is not inside an obstacle and can be reached, ...); a bad one exits with status 1 naming the "
             "field.\n"
             "On a terminal a progress bar shows best/mean fitness and the ETA; otherwise one line per "
             "generation\n"
             "(--progress chooses).\n"
             "Exit status: 0 finished, 1 bad input, 2 misuse, 130 stopped by a signal.\n");
}

int runEvolve(Args& args) {
  const auto preset = args.option("--preset");
  const auto arenaName = args.option("--arena");
  const auto goal = args.option("--goal");
  const auto fitnessName = args.option("--fitness");
  const auto seedText = args.option("--seed");
  const auto generations = args.integerIn("--generations", 0, kMaxCliGenerations);
  const bool learning = args.flag("--learning");
  const bool noLearning = args.flag("--no-learning");
  const auto episodes = args.integerIn("--episodes", 1, kMaxCliEpisodes);
  const long long threads = args.integerIn("--threads", 0, kMaxCliThreads).value_or(0);
  const std::string executor = args.string("--executor", "threads");
  const auto output = args.option("--output", "-o");
  const bool force = args.flag("--force");
  const ProgressMode progress = progressOption(args, stdoutIsTerminal());
  const auto pos = args.positionals();
  args.finish();

  if (preset && !pos.empty()) throw UsageError("give an experiment file or --preset, not both");
  if (!preset && pos.size() != 1) throw UsageError("expected one experiment file (or --preset NAME)");
  if (!output) throw UsageError("-o RUN.db is required");
  if (learning && noLearning) throw UsageError("--learning and --no-learning contradict each other");

  if (!force && std::filesystem::exists(*output))
    throw Error(*output + ": already exists; use --force to overwrite it, or 'recolab-cli resume " + *output +
                "' to continue that run");

  evolution::Experiment e = preset ? evolution::loadPreset(*preset) : evolution::loadExperiment(pos[0]);
  if (arenaName) {
    e.arenaFile = *arenaName;
    e.arena = arena::loadArena(resolveData(*arenaName, "arenas", ".json"));
  }
  if (goal) e.goal = *goal;
  if (fitnessName) e.fitness.name = *fitnessName;
  if (seedText) {
    try {
      std::size_t n = 0;
      const unsigned long long s = std::stoull(*seedText, &n);
      if (n != seedText->size() || (*seedText)[0] == '-') throw std::invalid_argument("seed");
      e.seed = s;
    } catch (const std::exception&) {
      throw UsageError("--seed: expected a non-negative integer, got '" + *seedText + "'");
    }
  }
  if (generations) e.ea.generations = static_cast<int>(*generations);
  if (learning) e.learning.enabled = true;
  if (noLearning) e.learning.enabled = false;
  if (episodes) e.learning.episodes = static_cast<int>(*episodes);
  evolution::validateExperiment(e);
  // Fail on a missing MPI build before the database is created.
  {
    const auto names = evolution::executorNames();
    if (std::find(names.begin(), names.end(), executor) == names.end())
      (void)evolution::makeExecutor(executor, 1);
  }

  evolution::RunStore store = evolution::RunStore::create(*output, e, force);
  std::cout << "experiment '" << e.name << "': mu " << e.ea.mu << ", lambda " << e.ea.lambda << " ("
            << (e.ea.plus ? "plus" : "comma") << "), " << e.ea.generations << " generations, fitness "
            << e.fitness.name << (e.goal.empty() ? "" : " to goal " + e.goal) << ", arena " << e.arena.name
            << ", seed " << e.seed << (e.learning.enabled ? ", learning on" : "") << "\n";
  return runEvolution(store, executor, static_cast<int>(threads), e.ea.generations, progress, "evolve");
}

const bool kEvolveRegistered =
    registerCommand({"evolve", "run evolution into a run database", "", runEvolve, evolveUsage});

}  // namespace
}  // namespace recolab::cli
