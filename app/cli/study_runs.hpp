// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A study's runs in its directory, for `recolab-cli study` (cmd_study.cpp; study_runs.cpp): where a run's
// files are, the state a run is in (read from its summary or database and checked against the study), the
// physics revision the study's runs share, and the summary written when a run finishes (docs/studies.md).

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"
#include "recolab/evolution/study.hpp"
#include "recolab/sim/revisions.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::cli {

/// A run's files: its summary and best robot (DIR/runs/, committed) and its database (DIR/databases/).
struct RunFiles {
  std::filesystem::path summary, robot, database;
};

RunFiles filesOf(const std::filesystem::path& dir, const evolution::StudyRun& run);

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

/// "done", "partial" or "to do" (--list).
const char* kindName(RunStatus::Kind k);

/// What a run has stored, read once when a study starts: its summary, if it has one (checked to be one), and
/// the physics revision that, or else its database, records (none for a run not started). Without a summary
/// the database stays open, read-only, for the run's state (statusOf): it is opened once.
struct StoredRun {
  std::optional<Json> summary;
  std::optional<int> revision;
  std::shared_ptr<const evolution::RunStore> database;
};

/// Reads what `run` has stored in `dir`.
StoredRun readStored(const std::filesystem::path& dir, const evolution::StudyRun& run);

/// The study's revision (see StudyRevision) from what its runs have stored (`stored`, by run id).
StudyRevision studyRevision(const std::vector<evolution::StudyRun>& runs,
                            const std::map<std::string, StoredRun>& stored);

/// The run's experiment as a run of `revision` computes it (the study's settings kept, the others that
/// revision's).
evolution::Experiment runExperiment(const evolution::StudyRun& run, int revision);

/// Where `run` stands in `dir`, from its summary (`stored`, as readStored read it) or else its database; one
/// made with another experiment than the study now gives it is refused, naming the first difference.
/// `studyRev`: the study's (studyRevision); a run of another one is refused, or with `listing` reported
/// (RunStatus::revision, as are runs of a revision not this build's).
RunStatus statusOf(const std::filesystem::path& dir, const evolution::StudyRun& run, const StoredRun& stored,
                   int studyRev, bool listing);

/// The run's summary and best robot, from its complete database; returns the summary written.
Json summarise(const std::filesystem::path& dir, const evolution::Study& study,
               const evolution::StudyRun& run, const evolution::RunStore& store, int threads);

}  // namespace recolab::cli
