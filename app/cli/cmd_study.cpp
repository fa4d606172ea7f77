// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli study: runs every cell × seed of a study file into a study directory, resumably, with one
// progress line; `study report DIR` turns the run summaries into a report with figures (docs/studies.md).

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "evolve_run.hpp"
#include "progress.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/study.hpp"
#include "recolab/sim/revisions.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {
namespace {

namespace fs = std::filesystem;
using evolution::StudyRun;

constexpr const char* kSummaryFormat = "recolab-study-run";
constexpr int kSummaryVersion = 1;

struct RunFiles {
  fs::path summary, robot, database;
};

RunFiles filesOf(const fs::path& dir, const StudyRun& run) {
  return {dir / "runs" / (run.id + ".json"), dir / "runs" / (run.id + ".robot.json"),
          dir / "databases" / (run.id + ".db")};
}

/// Where a run stands: finished (its summary covers the budget), partial (a database to continue, or to
/// summarise when it is complete), or not started.
struct RunStatus {
  enum Kind { Done, Partial, ToDo } kind = ToDo;
  int generation = -1;        ///< last complete generation
  long long evaluations = 0;  ///< evaluations already made
  int revision = 0;           ///< the physics revision it was computed with, if not this build's (--list)
};

/// The physics revision a study is computed with: that of the runs it already has, which must share one,
/// or this build's for a new study. An earlier revision this build still computes exactly is continued
/// with (its new runs are made with that revision's settings); `problem` says why a study cannot be
/// continued (runs of two revisions, or one this build no longer computes).
struct StudyRevision {
  int revision = sim::kPhysicsRevision;
  std::string problem;
};

const char* kindName(RunStatus::Kind k) {
  return k == RunStatus::Done ? "done" : k == RunStatus::Partial ? "partial" : "to do";
}

[[noreturn]] void refuseChanged(const fs::path& file, const StudyRun& run, const std::string& field) {
  throw Error(file.string() + ": run " + run.id +
              " was made with another experiment than the study now gives it (" + "first difference at " +
              field + "); the study file changed. Use a new -o DIR, or delete this run's " + "files (runs/" +
              run.id + ".*, databases/" + run.id + ".db) to run it again");
}

// The physics revision a run's summary, or else its database, records; nullopt for a run not started.
std::optional<int> storedRevision(const fs::path& dir, const StudyRun& run) {
  const RunFiles files = filesOf(dir, run);
  if (fs::exists(files.summary)) {
    const Json j = readJsonFile(files.summary);
    const JsonCursor c(j, files.summary.string());
    if (c["format"].getString() != kSummaryFormat) c["format"].fail("not a study run summary");
    return static_cast<int>(c["physicsRevision"].getInt());
  }
  if (fs::exists(files.database))
    return evolution::RunStore::open(files.database, /*readOnly=*/true).physicsRevision();
  return std::nullopt;
}

StudyRevision studyRevision(const fs::path& dir, const std::vector<StudyRun>& runs) {
  StudyRevision out;
  const StudyRun* first = nullptr;
  int firstRevision = 0;
  for (const auto& run : runs) {
    const auto revision = storedRevision(dir, run);
    if (!revision) continue;
    if (!first) {
      first = &run;
      firstRevision = *revision;
    } else if (*revision != firstRevision) {
      out.problem = "run " + run.id + " was computed with physics revision " + std::to_string(*revision) +
                    " and run " + first->id + " with revision " + std::to_string(firstRevision) +
                    ", and one study's runs must share one physics. Use a new -o DIR for this build";
      return out;
    }
  }
  if (!first || firstRevision == sim::kPhysicsRevision) return out;
  out.revision = firstRevision;
  for (const auto& run : runs) {
    if (firstRevision > sim::kLastRecolab3Revision && firstRevision < sim::kPhysicsRevision &&
        sim::revisionStillComputed(firstRevision, run.experiment.sim.engine))
      continue;
    out.problem = "run " + first->id + " was computed with physics revision " +
                  std::to_string(firstRevision) + ", which this build (revision " +
                  std::to_string(sim::kPhysicsRevision) + ") does not compute" +
                  (run.id != first->id ? " for run " + run.id : std::string()) +
                  ", and one study's runs must share one physics. Use a new -o DIR for this build";
    return out;
  }
  return out;
}

// The run's experiment as a run of `revision` computes it (the study's settings kept, the others that
// revision's).
evolution::Experiment runExperiment(const StudyRun& run, int revision) {
  evolution::Experiment e = run.experiment;
  sim::applyRevision(e.sim, run.sim, revision, false);
  return e;
}

[[noreturn]] void refuseRevision(const fs::path& file, const StudyRun& run, int revision, int studyRevision) {
  throw Error(file.string() + ": run " + run.id + " was computed with physics revision " +
              std::to_string(revision) + "; this study is computed with revision " +
              std::to_string(studyRevision) + ", and one study's runs must share one physics");
}

// `revision`: the study's (studyRevision); a run of another one is refused, or with `listing` reported
// (RunStatus::revision, as are runs of a revision not this build's).
RunStatus statusOf(const fs::path& dir, const StudyRun& run, int studyRev, bool listing) {
  const RunFiles files = filesOf(dir, run);
  int otherRevision = 0;
  const int target = run.experiment.ea.generations;
  if (fs::exists(files.summary)) {
    const Json j = readJsonFile(files.summary);
    const JsonCursor c(j, files.summary.string());
    if (c["format"].getString() != kSummaryFormat) c["format"].fail("not a study run summary");
    const int revision = static_cast<int>(c["physicsRevision"].getInt());
    if (revision != studyRev && !listing) refuseRevision(files.summary, run, revision, studyRev);
    if (revision != sim::kPhysicsRevision) otherRevision = revision;
    // Read as the run database reads its experiment, so that it compares with the study's run of that
    // revision.
    const evolution::Experiment stored = evolution::storedExperimentFromJson(c["experiment"], revision);
    if (const auto d = evolution::firstExperimentDifference(runExperiment(run, revision), stored); !d.empty())
      refuseChanged(files.summary, run, d);
    RunStatus s;
    const JsonCursor gens = c["generations"];
    for (std::size_t i = 0; i < gens.size(); ++i) s.evaluations += gens.at(i)["evaluations"].getInt();
    s.generation = gens.size() ? static_cast<int>(gens.at(gens.size() - 1)["generation"].getInt()) : -1;
    s.revision = otherRevision;
    if (s.generation >= target) {
      s.kind = RunStatus::Done;
      return s;
    }
    if (!fs::exists(files.database)) return RunStatus{};  // extended budget, database elsewhere: start again
  }
  if (!fs::exists(files.database)) return RunStatus{};
  const evolution::RunStore store = evolution::RunStore::open(files.database, /*readOnly=*/true);
  if (store.physicsRevision() != studyRev && !listing)
    refuseRevision(files.database, run, store.physicsRevision(), studyRev);
  if (store.physicsRevision() != sim::kPhysicsRevision) otherRevision = store.physicsRevision();
  if (const auto d = evolution::firstExperimentDifference(runExperiment(run, store.physicsRevision()),
                                                          store.experiment());
      !d.empty())
    refuseChanged(files.database, run, d);
  RunStatus s;
  s.kind = RunStatus::Partial;
  s.revision = otherRevision;
  s.generation = store.state().generation;
  for (const auto& g : store.stats()) s.evaluations += g.evaluations;
  return s;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Writes through a temporary file and a rename, so a summary is either whole or absent.
void writeJsonAtomically(const fs::path& file, const Json& j) {
  const fs::path tmp = file.string() + ".tmp";
  writeJsonFile(tmp, j);
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw Error(file.string() + ": cannot write: " + ec.message());
}

/// What lifetime learning did over the whole run: every robot that learned, its reward per episode
/// (averaged over the robots, episode by episode) and its fitness gain (after minus before learning).
Json learningSummary(const evolution::RunStore& store) {
  std::vector<double> rewardSum;
  std::vector<int> rewardCount;
  double gainSum = 0;
  int learned = 0, skipped = 0;
  for (const auto& r : store.allRobots()) {
    const auto& l = r.result.learning;
    if (!l || l->skipped || !r.result.fitnessBeforeLearning) {
      ++skipped;
      continue;
    }
    ++learned;
    gainSum += r.result.score.fitness - *r.result.fitnessBeforeLearning;
    if (rewardSum.size() < l->episodeRewards.size()) {
      rewardSum.resize(l->episodeRewards.size(), 0.0);
      rewardCount.resize(l->episodeRewards.size(), 0);
    }
    for (std::size_t e = 0; e < l->episodeRewards.size(); ++e) {
      rewardSum[e] += l->episodeRewards[e];
      ++rewardCount[e];
    }
  }
  Json meanReward = Json::array();
  for (std::size_t e = 0; e < rewardSum.size(); ++e) meanReward.push_back(rewardSum[e] / rewardCount[e]);
  return {{"robots", learned},
          {"skipped", skipped},
          {"meanGain", learned ? Json(gainSum / learned) : Json()},
          {"meanEpisodeReward", meanReward}};
}

/// The run's summary and best robot, from its complete database; returns the summary written.
Json summarise(const fs::path& dir, const evolution::Study& study, const StudyRun& run,
               const evolution::RunStore& store, int threads) {
  const RunFiles files = filesOf(dir, run);
  const auto stats = store.stats();
  if (stats.empty()) throw Error(files.database.string() + ": no complete generation to summarise");
  Json generations = Json::array();
  double wall = 0;
  for (const auto& g : stats) {
    generations.push_back({{"generation", g.generation},
                           {"best", g.best},
                           {"mean", g.mean},
                           {"sd", g.stddev},
                           {"worst", g.worst},
                           {"diversity", g.diversity},
                           {"evaluations", g.evaluations},
                           {"invalid", g.invalid}});
    wall += g.seconds;
  }
  const auto population = store.population(stats.back().generation);
  if (population.empty()) throw Error(files.database.string() + ": the last generation has no population");
  const auto& best = population.front();
  robot::saveRobot(files.robot, best.robot);
  const auto first = store.firstGoalGeneration();
  Json levels = Json::object();
  for (const auto& [factor, label] : run.levels) levels[factor] = label;
  const auto& score = best.result.score;
  Json summary{
      {"format", kSummaryFormat},
      {"version", kSummaryVersion},
      {"study", study.name},
      {"cell", run.cell},
      {"levels", levels},
      {"seed", run.seed},
      {"experiment", evolution::toJson(run.experiment)},
      {"recolab", version()},
      {"physicsRevision", store.physicsRevision()},
      {"generations", generations},
      {"success", first.has_value()},
      {"firstGenerationToGoal", first ? Json(*first) : Json()},
      {"finalBestReachedGoal", score.reachedGoal},
      {"best",
       {{"id", best.robot.provenance.id},
        {"born", best.robot.provenance.generation},
        {"fitness", score.fitness},
        {"terms", evolution::termsToJson(score.terms)},
        {"reachedGoal", score.reachedGoal},
        {"reachTime", score.reachTime},
        {"fitnessBeforeLearning",
         best.result.fitnessBeforeLearning ? Json(*best.result.fitnessBeforeLearning) : Json()},
        {"robotFile", files.robot.filename().string()}}},
      {"wallSeconds", wall},
      {"machine",
       {{"host", hostName()},
        {"cores", std::thread::hardware_concurrency()},
        {"threads", threads > 0 ? static_cast<unsigned>(threads) : std::thread::hardware_concurrency()}}},
      {"finished", utcNow()}};
  if (run.experiment.learning.enabled) summary["learning"] = learningSummary(store);
  writeJsonAtomically(files.summary, summary);
  return summary;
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

const char* kUsage =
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
    "\n"
    "  -o, --output DIR   the study directory (created if needed)\n"
    "  --threads N        evaluation threads per generation (0 = all cores; default 0)\n"
    "  --executor E       threads | mpi (default threads)\n"
    "  --eval-timeout S   with mpi: a worker silent for S s is declared lost (default 60)\n"
    "  --list             print each run's state and the evaluations left, and run nothing\n"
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
  // The physics the study's runs share (over all its cells, also with --cell): a study begun with an
  // earlier revision that this build still computes goes on with it, its new runs made with its settings.
  const StudyRevision revision = studyRevision(dir, runs);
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
    statuses.push_back(statusOf(dir, run, revision.revision, list));
    planned += evolution::plannedEvaluations(run.experiment);
    made += statuses.back().evaluations;
    if (statuses.back().kind == RunStatus::Done) ++done;
  }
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
      std::printf("  %-28s %-8s generation %d/%d, %lld/%lld evaluations", runs[i].id.c_str(),
                  kindName(s.kind), s.generation, runs[i].experiment.ea.generations,
                  std::min(s.evaluations, want), want);
      if (s.revision != 0) {
        std::printf(", physics revision %d", s.revision);
        ++otherRevisions;
      }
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
  for (const std::size_t i : order) {
    if (statuses[i].kind == RunStatus::Done) continue;
    if (!runOne(dir, study, runs[i], statuses[i], revision.revision, *executor, static_cast<int>(threads),
                control, progress)) {
      progress.end(false);
      std::cerr << "study stopped during run " << runs[i].id
                << " (its unfinished generation is discarded); continue with:\n  recolab-cli study "
                << studyFile.string() << " -o " << dir.string() << (cell ? " --cell " + *cell : std::string())
                << "\n";
      return 130;
    }
  }
  progress.end(true);
  std::cout << "study " << study.name << (cell ? ", cell " + *cell : std::string()) << ": all " << runs.size()
            << " runs done; report with:\n  recolab-cli study report " << dir.string() << "\n";
  return 0;
}

const bool registered = registerCommand(
    {"study", "run a study (cells x seeds) resumably; report it with figures", kUsage, runStudy});

}  // namespace
}  // namespace recolab::cli
