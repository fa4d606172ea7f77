// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli study: runs every cell × seed of a study file into a study directory, resumably, with one
// progress line; `study report DIR` turns the run summaries into a report with figures (docs/studies.md).
// The runs in the study directory (their files, states, physics revision and summaries): study_runs.hpp.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "cli.hpp"
#include "evolve_run.hpp"
#include "progress.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/parameters.hpp"
#include "recolab/evolution/study.hpp"
#include "recolab/sim/revisions.hpp"
#include "study_runs.hpp"

namespace recolab::cli {
namespace {

namespace fs = std::filesystem;
using evolution::StudyRun;

/// Who writes a run, as RunStore::writerOf tells it ("PID 1234: recolab-cli study ...").
std::string writerText(const std::string& writer) {
  return writer.empty() ? "a process yet to record its PID" : writer;
}

/// The study's progress: a status line (bar mode), per-run lines, or JSON events.
class Progress {
 public:
  Progress(ProgressMode mode, const evolution::Study& study, std::size_t runs, std::size_t done,
           long long planned, long long made)
      : out_(mode, stdout), study_(study), runs_(runs), done_(done), planned_(planned), made_(made) {}

  void start() {
    out_.event({{"event", "start"},
                {"command", "study"},
                {"study", study_.name},
                {"runs", runs_},
                {"runsDone", done_}});
  }

  void generation(const StudyRun& run, const evolution::GenerationStats& s) {
    session_ += s.evaluations;
    if (!out_.json()) return;
    Json event = generationEvent(s, run.experiment.ea.generations);
    event["run"] = run.id;
    event["etaSeconds"] = secondsOrNull(eta(0));
    out_.event(std::move(event));
  }

  void within(const StudyRun& run, int generation, int doneInGeneration, int total) {
    if (!out_.bar()) return;
    char text[512];
    std::snprintf(text, sizeof text, "study %s: %zu/%zu runs done | %s generation %d/%d (%d/%d) | ETA %s",
                  study_.name.c_str(), done_, runs_, run.id.c_str(), generation,
                  run.experiment.ea.generations, doneInGeneration, total,
                  formatDuration(eta(doneInGeneration)).c_str());
    out_.status(text);
  }

  void finished(const StudyRun& run, const Json& summary) {
    ++done_;
    const Json& best = summary["best"];
    const Json& first = summary["firstGenerationToGoal"];
    out_.event({{"event", "run"},
                {"run", run.id},
                {"runsDone", done_},
                {"of", runs_},
                {"best", best["fitness"]},
                {"firstGenerationToGoal", first},
                {"etaSeconds", secondsOrNull(eta(0))}});
    std::ostringstream line;
    line << "run " << run.id << " (" << done_ << "/" << runs_ << "): best " << best["fitness"].get<double>();
    if (!run.experiment.goal.empty())
      line << ", goal "
           << (first.is_null() ? "never reached" : "first reached in generation " + first.dump());
    line << "; study ETA " << formatDuration(eta(0));
    out_.line(line.str());
  }

  /// A run this process leaves to another that is writing it (`writer` says which); its `remaining`
  /// evaluations leave the ETA.
  void leftToWriter(const StudyRun& run, long long remaining, const std::string& writer) {
    planned_ -= remaining;
    out_.event(
        {{"event", "leftToWriter"}, {"run", run.id}, {"runsDone", done_}, {"of", runs_}, {"writer", writer}});
    out_.line("run " + run.id + ": left to the process writing it (" + writer + ")");
  }

  /// A run another process finished since this one started; its `remaining` evaluations leave the ETA.
  void finishedElsewhere(const StudyRun& run, long long remaining) {
    planned_ -= remaining;
    ++done_;
    out_.event({{"event", "finishedElsewhere"},
                {"run", run.id},
                {"runsDone", done_},
                {"of", runs_},
                {"writer", Json()}});
    out_.line("run " + run.id + " (" + std::to_string(done_) + "/" + std::to_string(runs_) +
              "): finished by another process meanwhile");
  }

  void end(bool finished) {
    out_.clear();
    out_.event({{"event", "done"},
                {"status", finished ? "finished" : "stopped"},
                {"runsDone", done_},
                {"of", runs_}});
  }

 private:
  double eta(int extra) const {
    const double elapsed = out_.elapsed();
    const long long session = session_ + extra;
    if (session <= 0) return -1;
    return static_cast<double>(std::max(0LL, planned_ - made_ - session)) * elapsed /
           static_cast<double>(session);
  }

  ProgressReporter out_;
  const evolution::Study& study_;
  std::size_t runs_, done_;
  long long planned_, made_, session_ = 0;
};

/// Runs (or continues, or summarises) one run. Returns false when stopped by a signal.
bool runOne(const fs::path& dir, const evolution::Study& study, const StudyRun& run, const RunStatus& status,
            int revision, evolution::Executor& executor, int threads, evolution::RunControl& control,
            Progress& progress) {
  const RunFiles files = filesOf(dir, run);
  const int target = run.experiment.ea.generations;
  evolution::RunStore store =
      status.kind == RunStatus::Partial
          ? evolution::RunStore::open(files.database)
          : evolution::RunStore::create(files.database, run.experiment, /*overwrite=*/true, revision);
  if (store.state().generation < target) {
    evolution::RunCallbacks callbacks;
    callbacks.onGeneration = [&](const evolution::GenerationStats& s,
                                 const std::vector<evolution::StoredRobot>&) { progress.generation(run, s); };
    callbacks.onProgress = [&](int generation, int done, int total) {
      progress.within(run, generation, done, total);
    };
    store.setMeta("status", "running");
    store.setMeta("executor", executor.name());
    evolution::Evolver evolver(store, executor);
    const int last = evolver.run(target, &control, callbacks);
    if (last < target) {
      store.setMeta("status", "stopped");
      return false;
    }
    store.setMeta("status", "finished");
  }
  progress.finished(run, summarise(dir, study, run, store, threads));
  return true;
}

const char* kStudyUsage =
    "usage: recolab-cli study STUDY.json -o DIR [--threads N] [--executor threads|mpi] [--list] [--cell "
    "CELL]\n"
    "                         [--progress auto|bar|lines|json|none]\n"
    "       recolab-cli study report DIR\n"
    "\n"
    "Runs a study: every cell (one level of each factor) with every seed, each an evolution run. A run's\n"
    "database goes to DIR/databases/, and when it finishes a small summary and its best robot go to\n"
    "DIR/runs/ (commit those; the databases are large). Run the same command again to continue a stopped\n"
    "study: finished runs are kept, an unfinished one resumes from its last complete generation with\n"
    "identical results, and a run whose database is missing (another machine) starts again. A study file\n"
    "that now gives a run another experiment is refused, naming the run and the field; raising\n"
    "budget.generations extends the finished runs. A study keeps the physics revision it was begun with:\n"
    "one of an earlier revision this build still computes goes on with that revision's physics, its new "
    "runs\n"
    "too. Format: docs/studies.md.\n"
    "\n";

// After the budget's keys (studyUsage()).
const char* kStudyOptions =
    "\n"
    "  -o, --output DIR   the study directory (created if needed)\n"
    "  --threads N        evaluation threads per generation (0 = all cores; default 0)\n"
    "  --executor E       threads | mpi (default threads)\n"
    "  --eval-timeout S   with mpi: a worker silent for S s is declared lost (default 60)\n"
    "  --list             print each run's state (and the process writing it, if another is) and the\n"
    "                     evaluations left, and run nothing\n"
    "  --cell CELL        only that cell's runs (a cell is its levels' labels joined by '-', as in the run\n"
    "                     names); the others are left to a later call\n"
    "  --progress MODE    auto (default: a status line on a terminal, else a line per finished run), bar,\n"
    "                     lines, json (JSON Lines on stderr: start, a generation event per generation of\n"
    "                     each run, a run event per finished run, done; docs/analysis.md) or none\n"
    "\n"
    "study report DIR writes DIR/report.md and DIR/figures/ from DIR/study.json and DIR/runs/ with\n"
    "tools/study-report.py (Debian's python3 with python3-matplotlib and python3-scipy; $RECOLAB_PYTHON\n"
    "names another interpreter).\n"
    "\n"
    "Exit status: 0 finished, 1 bad input, 2 misuse, 130 stopped by a signal.\n";

int runReport(const std::vector<std::string>& pos) {
  if (pos.size() != 2) throw UsageError("study report: expected one study directory");
  const fs::path dir = pos[1];
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a directory");
  if (!fs::exists(dir / "study.json"))
    throw Error(dir.string() +
                ": no study.json (a study directory is made by 'recolab-cli study STUDY.json -o DIR')");
  const fs::path script = dataFile("tools/study-report.py");
  std::string python = "python3";
  if (const char* env = std::getenv("RECOLAB_PYTHON"); env && *env)
    python = env;
  else if (fs::exists("/usr/bin/python3"))
    python = "/usr/bin/python3";  // Debian's, which has python3-matplotlib; not a user's virtualenv
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> argv{python, script.string(), dir.string()};
  if (!ec) {
    argv.emplace_back("--cli");
    argv.push_back(self.string());
  }
  std::vector<char*> cargv;
  cargv.reserve(argv.size() + 1);
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw Error("study report: cannot start " + python);
  if (pid == 0) {
    execvp(cargv[0], cargv.data());
    std::fprintf(stderr, "recolab-cli study report: cannot run %s (install Debian's python3)\n", cargv[0]);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("study report: lost the report script");
  }
  return WIFEXITED(status) ? (WEXITSTATUS(status) == 0 ? 0 : 1) : 1;
}

int runStudy(Args& args) {
  const long long threads = args.integerIn("--threads", 0, kMaxCliThreads).value_or(0);
  const std::string executorName = args.string("--executor", "threads");
  const auto output = args.option("--output", "-o");
  const bool list = args.flag("--list");
  const auto cell = args.option("--cell");
  const ProgressMode progressMode = progressOption(args, stdoutIsTerminal());
  const auto pos = args.positionals();
  args.finish();
  if (!pos.empty() && pos[0] == "report") {
    if (output || list || cell) throw UsageError("study report: takes only the study directory");
    return runReport(pos);
  }
  if (pos.size() != 1) throw UsageError("expected one study file");
  if (!output) throw UsageError("-o DIR is required");

  const fs::path studyFile = pos[0];
  const evolution::Study study = evolution::loadStudy(studyFile);
  auto runs = evolution::expandStudy(study, studyFile.string());
  const fs::path dir = *output;
  // What each run has stored, read once: for the study's revision here and for each run's state below.
  std::map<std::string, StoredRun> stored;
  for (const auto& run : runs) stored.emplace(run.id, readStored(dir, run));
  // The physics the study's runs share (over all its cells, also with --cell): a study begun with an
  // earlier revision that this build still computes goes on with it, its new runs made with its settings.
  const StudyRevision revision = studyRevision(runs, stored);
  if (!revision.problem.empty() && !list) throw Error(dir.string() + ": " + revision.problem);

  if (cell) {
    // Only that cell's runs (the others are left as they are, to be run later).
    const auto cells = evolution::studyCells(study);
    if (std::find(cells.begin(), cells.end(), *cell) == cells.end()) {
      std::string known;
      for (const auto& c : cells) known += (known.empty() ? "" : ", ") + c;
      throw UsageError("--cell: study " + study.name + " has no cell '" + *cell + "' (its cells: " + known +
                       ")");
    }
    std::erase_if(runs, [&](const evolution::StudyRun& r) { return r.cell != *cell; });
  }

  // Every run's state, checked against the study before any work starts.
  std::vector<RunStatus> statuses;
  long long planned = 0, made = 0;
  std::size_t done = 0;
  for (const auto& run : runs) {
    statuses.push_back(statusOf(dir, run, stored.at(run.id), revision.revision, list));
    planned += evolution::plannedEvaluations(run.experiment);
    made += statuses.back().evaluations;
    if (statuses.back().kind == RunStatus::Done) ++done;
  }
  stored.clear();  // read: not kept while the runs run
  if (list) {
    if (cell)
      std::printf("study %s, cell %s: %zu run(s)\n", study.name.c_str(), cell->c_str(), runs.size());
    else
      std::printf("study %s: %zu run(s), %zu cell(s) x %zu seed(s)\n", study.name.c_str(), runs.size(),
                  evolution::studyCells(study).size(), study.seeds.size());
    int otherRevisions = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& s = statuses[i];
      const long long want = evolution::plannedEvaluations(runs[i].experiment);
      // A run with no complete generation yet (not even generation 0, the first population) has none
      // to show.
      if (s.generation >= 0)
        std::printf("  %-28s %-8s generation %d/%d, %lld/%lld evaluations", runs[i].id.c_str(),
                    kindName(s.kind), s.generation, runs[i].experiment.ea.generations,
                    std::min(s.evaluations, want), want);
      else
        std::printf("  %-28s %-8s no generation yet of %d, %lld/%lld evaluations", runs[i].id.c_str(),
                    kindName(s.kind), runs[i].experiment.ea.generations, std::min(s.evaluations, want), want);
      if (s.revision != 0) {
        std::printf(", physics revision %d", s.revision);
        ++otherRevisions;
      }
      if (s.kind != RunStatus::Done)
        if (const auto writer = evolution::RunStore::writerOf(filesOf(dir, runs[i]).database))
          std::printf(", being written by %s", writerText(*writer).c_str());
      std::printf("\n");
    }
    std::printf("%zu of %zu runs done; %lld of %lld evaluations left\n", done, runs.size(),
                std::max(0LL, planned - made), planned);
    if (!revision.problem.empty())
      std::printf("%d run(s) were computed with another physics revision than this build's (%d): %s\n",
                  otherRevisions, sim::kPhysicsRevision, revision.problem.c_str());
    else if (revision.revision != sim::kPhysicsRevision)
      std::printf(
          "the study is computed with physics revision %d: this build (revision %d) continues it "
          "with that revision's physics, its new runs too\n",
          revision.revision, sim::kPhysicsRevision);
    return 0;
  }

  for (auto& run : runs) run.experiment = runExperiment(run, revision.revision);
  fs::create_directories(dir / "runs");
  fs::create_directories(dir / "databases");
  writeJsonFile(dir / "study.json", readJsonFile(studyFile));
  std::cout << "study " << study.name << ": " << runs.size() << " run(s), " << done << " done";
  if (revision.revision != sim::kPhysicsRevision)
    std::cout << "; physics revision " << revision.revision << " (the study's; this build's is "
              << sim::kPhysicsRevision << ")";
  std::cout << "\n" << std::flush;
  Progress progress(progressMode, study, runs.size(), done, planned, made);
  progress.start();
  if (done == runs.size()) {
    progress.end(true);
    return 0;
  }

  auto executor = evolution::makeExecutor(executorName, static_cast<int>(threads));
  evolution::RunControl control;
  StopOnSignals signals(control);
  // Seed by seed: each round of seeds completes one replicate of every cell, so a study stopped half-way
  // still compares every cell.
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) order[i] = i;
  const std::size_t seeds = study.seeds.size();
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(a % seeds, a / seeds) < std::pair(b % seeds, b / seeds);
  });
  // Several processes may share one study directory (two machines on one file system, or a second process
  // for another core): each run is written by one at a time (RunStore's writer lock), so a run another
  // process is writing is left to it, and each run's state is read again just before it is taken.
  std::vector<std::string> leftToOthers;
  for (const std::size_t i : order) {
    if (statuses[i].kind == RunStatus::Done) continue;
    const long long want = evolution::plannedEvaluations(runs[i].experiment);
    const long long remaining = std::max(0LL, want - std::min(statuses[i].evaluations, want));
    if (const auto writer = evolution::RunStore::writerOf(filesOf(dir, runs[i]).database)) {
      progress.leftToWriter(runs[i], remaining, writerText(*writer));
      leftToOthers.push_back(runs[i].id);
      continue;
    }
    statuses[i] = statusOf(dir, runs[i], readStored(dir, runs[i]), revision.revision, false);
    if (statuses[i].kind == RunStatus::Done) {
      progress.finishedElsewhere(runs[i], remaining);
      continue;
    }
    bool ran = false;
    try {
      ran = runOne(dir, study, runs[i], statuses[i], revision.revision, *executor, static_cast<int>(threads),
                   control, progress);
    } catch (const evolution::RunBeingWritten& e) {  // taken by another process since it was looked at
      progress.leftToWriter(runs[i], remaining, e.what());
      leftToOthers.push_back(runs[i].id);
      continue;
    }
    if (!ran) {
      progress.end(false);
      std::cerr << "study stopped during run " << runs[i].id
                << " (its unfinished generation is discarded); continue with:\n  recolab-cli study "
                << studyFile.string() << " -o " << dir.string() << (cell ? " --cell " + *cell : std::string())
                << "\n";
      return 130;
    }
  }
  progress.end(true);
  if (!leftToOthers.empty()) {
    std::string which;
    for (const auto& id : leftToOthers) which += (which.empty() ? "" : ", ") + id;
    std::cout << "study " << study.name << (cell ? ", cell " + *cell : std::string()) << ": "
              << runs.size() - leftToOthers.size() << " of " << runs.size() << " runs done; "
              << leftToOthers.size() << " left to the processes writing them (" << which
              << "); run the same command when they end to check the study is complete\n";
    return 0;
  }
  std::cout << "study " << study.name << (cell ? ", cell " + *cell : std::string()) << ": all " << runs.size()
            << " runs done; report with:\n  recolab-cli study report " << dir.string() << "\n";
  return 0;
}

// The usage with the budget's keys, from the study's budget table and the parameter table (complete only
// once every static initialiser has run: built when first asked for).
std::string studyUsage() {
  std::string budget = "A study file's \"budget\" sets these experiment fields for every run:\n";
  for (const evolution::StudyBudgetField& f : evolution::studyBudgetFields()) {
    const evolution::Parameter& p = f.parameter();
    std::string line = "  " + std::string(f.key);
    line.resize(21, ' ');
    line += std::string(f.pointer) + ", " + p.rangeText();
    if (!p.unit.empty()) line += " " + p.unit;
    budget += line + "\n";
  }
  return kStudyUsage + budget + kStudyOptions;
}

const bool kStudyRegistered = registerCommand(
    {"study", "run a study (cells x seeds) resumably; report it with figures", "", runStudy, studyUsage});

}  // namespace
}  // namespace recolab::cli
