// SPDX-License-Identifier: GPL-3.0-or-later
// A study's runs in its directory (study_runs.hpp): their files, their state read from a summary or a
// database and checked against the study, the physics revision they share, and a finished run's summary
// and best robot.

#include "study_runs.hpp"

#include <unistd.h>

#include <ctime>
#include <optional>
#include <system_error>
#include <thread>

#include "cli.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::cli {
namespace {

namespace fs = std::filesystem;
using evolution::StudyRun;

constexpr const char* kSummaryFormat = "recolab-study-run";
constexpr int kSummaryVersion = 1;

[[noreturn]] void refuseChanged(const fs::path& file, const StudyRun& run, const std::string& field) {
  throw Error(file.string() + ": run " + run.id +
              " was made with another experiment than the study now gives it (" + "first difference at " +
              field + "); the study file changed. Use a new -o DIR, or delete this run's " + "files (runs/" +
              run.id + ".*, databases/" + run.id + ".db) to run it again");
}

[[noreturn]] void refuseRevision(const fs::path& file, const StudyRun& run, int revision, int studyRevision) {
  throw Error(file.string() + ": run " + run.id + " was computed with physics revision " +
              std::to_string(revision) + "; this study is computed with revision " +
              std::to_string(studyRevision) + ", and one study's runs must share one physics");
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

}  // namespace

RunFiles filesOf(const fs::path& dir, const StudyRun& run) {
  return {dir / "runs" / (run.id + ".json"), dir / "runs" / (run.id + ".robot.json"),
          dir / "databases" / (run.id + ".db")};
}

const char* kindName(RunStatus::Kind k) {
  return k == RunStatus::Done ? "done" : k == RunStatus::Partial ? "partial" : "to do";
}

StoredRun readStored(const fs::path& dir, const StudyRun& run) {
  const RunFiles files = filesOf(dir, run);
  StoredRun out;
  if (fs::exists(files.summary)) {
    out.summary = readJsonFile(files.summary);
    const JsonCursor c(*out.summary, files.summary.string());
    if (c["format"].getString() != kSummaryFormat) c["format"].fail("not a study run summary");
    out.revision = static_cast<int>(c["physicsRevision"].getInt());
  } else if (fs::exists(files.database)) {
    out.database = std::make_shared<const evolution::RunStore>(
        evolution::RunStore::open(files.database, /*readOnly=*/true));
    out.revision = out.database->physicsRevision();
  }
  return out;
}

StudyRevision studyRevision(const std::vector<StudyRun>& runs,
                            const std::map<std::string, StoredRun>& stored) {
  StudyRevision out;
  const StudyRun* first = nullptr;
  int firstRevision = 0;
  for (const auto& run : runs) {
    const auto& revision = stored.at(run.id).revision;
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

evolution::Experiment runExperiment(const StudyRun& run, int revision) {
  evolution::Experiment e = run.experiment;
  sim::applyRevision(e.sim, run.sim, revision, false);
  return e;
}

RunStatus statusOf(const fs::path& dir, const StudyRun& run, const StoredRun& stored, int studyRev,
                   bool listing) {
  const RunFiles files = filesOf(dir, run);
  int otherRevision = 0;
  const int target = run.experiment.ea.generations;
  if (stored.summary) {
    const JsonCursor c(*stored.summary, files.summary.string());
    const int revision = *stored.revision;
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
  if (!stored.database && !fs::exists(files.database)) return RunStatus{};
  std::optional<evolution::RunStore> opened;  // a run with a summary whose budget the study extends
  if (!stored.database) opened.emplace(evolution::RunStore::open(files.database, /*readOnly=*/true));
  const evolution::RunStore& store = stored.database ? *stored.database : *opened;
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

}  // namespace recolab::cli
