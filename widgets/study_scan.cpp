// SPDX-License-Identifier: GPL-3.0-or-later
// Scanning a study's runs: reading a run's summary or its database, each only when its files changed.
#include "study_scan.hpp"

#include <exception>
#include <functional>
#include <optional>

#include "recolab/common/error.hpp"
#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::widgets::studyscan {

namespace fs = std::filesystem;

namespace {

std::optional<FileStamp> fileStamp(const fs::path& file) {
  std::error_code ec;
  FileStamp s;
  s.time = fs::last_write_time(file, ec);
  if (ec) return std::nullopt;
  s.size = fs::file_size(file, ec);
  if (ec) return std::nullopt;
  return s;
}

/// A finished run from its summary (docs/studies.md); Error naming the file if it is not one.
StudyRunData readSummary(const RunFiles& run) {
  const std::string name = run.summary.string();
  const Json j = readJsonFile(run.summary);
  try {
    if (!j.is_object() || j.value("format", std::string()) != "recolab-study-run")
      throw Error(name + ": not a study run summary (\"format\": \"recolab-study-run\")");
    const std::string cell = j.at("cell").get<std::string>();
    const auto seed = j.at("seed").get<std::uint64_t>();
    if (cell != run.cell || seed != run.seed)
      throw Error(name + ": the summary of run " + cell + "-s" + std::to_string(seed) + ", not of " +
                  run.cell + "-s" + std::to_string(run.seed));
    StudyRunData r;
    r.label = run.label;
    r.state = StudyRunData::State::Finished;
    const Json& generations = j.at("generations");
    if (!generations.is_array()) throw Error(name + ": \"generations\" is not a list");
    for (const Json& g : generations) {
      evolution::GenerationStats s;
      s.generation = g.at("generation").get<int>();
      s.best = g.at("best").get<double>();
      s.mean = g.at("mean").get<double>();
      s.stddev = g.at("sd").get<double>();
      s.worst = g.at("worst").get<double>();
      r.generations.push_back(s);
    }
    r.generation = r.generations.empty() ? -1 : r.generations.back().generation;
    const Json& experiment = j.at("experiment");
    r.hasGoal = !experiment.value("goal", std::string()).empty();
    r.plannedGenerations = experiment.value(Json::json_pointer("/ea/generations"), 0);
    r.success = j.at("success").get<bool>();
    const Json& first = j.at("firstGenerationToGoal");
    if (!first.is_null()) r.firstGoalGeneration = first.get<int>();
    r.finalBest = j.at("best").at("fitness").get<double>();
    return r;
  } catch (const Json::exception& e) {
    throw Error(name + ": " + e.what());
  }
}

/// A run from its database, opened read-only (it may be being written). Finished when complete and
/// `completeIsFinished` (a study's run is finished once its summary exists).
StudyRunData readDatabase(const RunFiles& run, bool completeIsFinished) {
  const evolution::RunStore store = evolution::RunStore::open(run.database, /*readOnly=*/true);
  StudyRunData r;
  r.label = run.label;
  r.generations = store.stats();
  r.generation = store.state().generation;
  const evolution::Experiment e = store.experiment();
  r.plannedGenerations = e.ea.generations;
  r.hasGoal = !e.goal.empty();
  r.firstGoalGeneration = store.firstGoalGeneration();
  r.success = r.firstGoalGeneration.has_value();
  r.finalBest = r.generations.empty() ? 0.0 : r.generations.back().best;
  const bool complete = r.generation >= r.plannedGenerations;
  r.state = completeIsFinished && complete ? StudyRunData::State::Finished : StudyRunData::State::InProgress;
  return r;
}

/// `file` as cached if it has not changed, else read anew. A file that cannot be read keeps its last good
/// data; its error is reported unless it had some and `quietWhenCached` (a database read mid-commit).
std::optional<StudyRunData> cachedOrRead(const fs::path& file, const std::vector<FileStamp>& stamps,
                                         RunCache& cache, std::vector<std::string>& errors,
                                         bool quietWhenCached, const std::function<StudyRunData()>& read) {
  const auto it = cache.find(file);
  if (it != cache.end() && it->second.stamps == stamps) return it->second.data;
  try {
    StudyRunData data = read();
    cache[file] = CachedRun{stamps, data};
    return data;
  } catch (const std::exception& e) {  // Error, or a database that SQLite could not read this time
    if (it == cache.end() || !quietWhenCached) errors.emplace_back(e.what());
    if (it != cache.end()) return it->second.data;
    return std::nullopt;
  }
}

/// One run: from its summary if there is one, else from its database, else not started.
StudyRunData readRun(const RunFiles& run, RunCache& cache, std::vector<std::string>& errors) {
  if (!run.summary.empty()) {
    if (const auto stamp = fileStamp(run.summary)) {
      if (auto data =
              cachedOrRead(run.summary, {*stamp}, cache, errors, false, [&] { return readSummary(run); }))
        return *data;
      // A broken summary, never read well: the database may still say how far the run got.
    }
  }
  if (const auto stamp = fileStamp(run.database)) {
    // A commit changes the main file (checkpointed after every commit) or its write-ahead log.
    const std::vector<FileStamp> stamps{*stamp,
                                        fileStamp(run.database.string() + "-wal").value_or(FileStamp{})};
    const bool completeIsFinished = run.summary.empty();
    if (auto data = cachedOrRead(run.database, stamps, cache, errors, true,
                                 [&] { return readDatabase(run, completeIsFinished); }))
      return *data;
    StudyRunData r;  // there, but unreadable so far (e.g. still being created)
    r.label = run.label;
    r.state = StudyRunData::State::InProgress;
    return r;
  }
  StudyRunData r;
  r.label = run.label;
  return r;
}
}  // namespace

StudySnapshot scan(const std::vector<std::string>& factors, const std::vector<CellLayout>& cells,
                   RunCache& cache) {
  StudySnapshot s;
  s.factors = factors;
  for (const CellLayout& c : cells) {
    StudyCellData cell{c.name, c.levels, {}};
    for (const RunFiles& run : c.runs) cell.runs.push_back(readRun(run, cache, s.errors));
    s.cells.push_back(std::move(cell));
  }
  return s;
}

}  // namespace recolab::widgets::studyscan
