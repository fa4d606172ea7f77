// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The run database: one SQLite file per run, holding the experiment, every robot with its genome,
/// parents, operators, fitness and terms, per-generation statistics and populations, and the RNG state.
/// Each generation commits in one transaction, so a run killed at any moment resumes from the last
/// complete generation. While written the file is in WAL mode, checkpointed after every commit, so the
/// main file alone always holds the run up to its last commit; a closed run is one file (journal mode
/// DELETE). One process writes a run at a time (a lock on "RUN.db.lock"). No SQLite type appears here.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "recolab/evolution/evaluate.hpp"
#include "recolab/evolution/experiment.hpp"
#include "recolab/robot/robot.hpp"

namespace recolab::evolution {

/// Statistics of the population after one generation.
struct GenerationStats {
  int generation = 0;
  double best = 0, mean = 0, stddev = 0, worst = 0;
  double diversity = 0;   ///< measured from the genomes/genealogy (fraction of distinct body shapes, see
                          ///< population_stats.hpp and docs/formats-rundb.md)
  double inbreeding = 0;  ///< ΔF = 1 − (1 − 1/(2N))^t (Eq. 6.1)
  int evaluations = 0;    ///< robots evaluated in this generation
  int invalid = 0;        ///< of which invalid
  double seconds = 0;     ///< wall-clock time of this generation (informational)
  bool operator==(const GenerationStats& o) const;  ///< all but `seconds`
};

/// One robot as stored.
struct StoredRobot {
  robot::Robot robot;  ///< genome (after learning write-back, if Lamarckian)
  EvaluationResult result;
};

/// Everything needed to continue a run exactly.
struct RunState {
  int generation = -1;                    ///< last complete generation (-1: none yet)
  std::vector<std::uint64_t> population;  ///< ids, ranked best first
  std::string rngState;                   ///< evolver RNG (Rng::stateString)
  std::uint64_t nextRobotId = 1;
};

/// The Error of create() and a read-write open() while another process writes the run database (its
/// message names the file and that process): callers that share work between processes leave that run.
class RunBeingWritten : public Error {
 public:
  using Error::Error;
};

class RunStore {
 public:
  /// Creates a new run database (fails if `file` exists and `overwrite` is false). Fails, deleting nothing,
  /// with RunBeingWritten while another process writes `file` (the message names its PID and command).
  static RunStore create(const std::filesystem::path& file, const Experiment& experiment,
                         bool overwrite = false);
  /// The same for a run computed with physics revision `physicsRevision`: this build's, or an earlier one it
  /// still computes (sim::revisionStillComputed, after ReCoLab's earlier part layouts), whose settings
  /// `experiment` must already carry (sim::applyRevision): a study started with an earlier revision
  /// continues with it. Any other revision is an Error naming it.
  static RunStore create(const std::filesystem::path& file, const Experiment& experiment, bool overwrite,
                         int physicsRevision);
  /// Opens an existing run database: read-write (one writer at a time, as for create; a file that fails
  /// SQLite's integrity check is refused untouched), or read-only for viewers (no write access to the file
  /// or its directory needed). A file that is not a run database, or a damaged one, is an Error saying so.
  static RunStore open(const std::filesystem::path& file, bool readOnly = false);

  /// Whether another process is writing `file` now: the writer's description ("PID 1234: recolab-cli
  /// evolve ...", empty if it has not recorded it yet), or nothing if no process holds its writer lock.
  /// Cheap and never blocks (for viewers polling a run in progress); it creates, changes and removes nothing.
  static std::optional<std::string> writerOf(const std::filesystem::path& file);

  RunStore(RunStore&&) noexcept;
  RunStore& operator=(RunStore&&) noexcept;
  ~RunStore();

  const std::filesystem::path& file() const;
  Experiment experiment() const;
  RunState state() const;

  /// Atomically stores a generation: the new robots with their results, the population, stats and state.
  void commitGeneration(const std::vector<StoredRobot>& newRobots, const GenerationStats& stats,
                        const RunState& state);

  std::optional<StoredRobot> robot(std::uint64_t id) const;
  std::vector<StoredRobot> population(int generation) const;  ///< ranked, best first
  /// Id of each stored generation's best-ranked robot, by generation (one query, no genomes read).
  std::map<int, std::uint64_t> bestIds() const;
  std::vector<GenerationStats> stats() const;
  /// The generation in which a robot first reached the goal (the birth generation of the earliest robot
  /// that did), or nothing if none did.
  std::optional<int> firstGoalGeneration() const;
  /// Ancestors of `id` (breadth-first, each once), with the robot itself first.
  std::vector<StoredRobot> lineage(std::uint64_t id) const;
  /// Ids of robots that have `id` as a parent.
  std::vector<std::uint64_t> children(std::uint64_t id) const;
  /// All robots (id order) — for genealogy views and comparison tests. Genomes included.
  std::vector<StoredRobot> allRobots() const;
  /// Every robot in id order (parents before children), one at a time: what allRobots() gives, in the
  /// memory of one robot.
  void forEachRobot(const std::function<void(const StoredRobot&)>& visit) const;
  /// The ranked population (ids, best first) of every stored generation (one query, no genomes read).
  std::map<int, std::vector<std::uint64_t>> populationIds() const;
  /// Free-form key/value metadata (e.g. "status": running/finished, "executor").
  void setMeta(const std::string& key, const std::string& value);
  std::optional<std::string> meta(const std::string& key) const;
  /// The sim::kPhysicsRevision the run was computed with (databases from before revisions were recorded: 1).
  int physicsRevision() const;
  /// Empty if the run was computed with this build's physics; otherwise what differs, and what it means
  /// for resuming the run and replaying its robots.
  std::string physicsNotice() const;
  /// Non-empty for a run of an earlier physics revision that this build still computes exactly (revision 3;
  /// revision 2 on the bullet engine): which revision it resumes and replays on.
  std::string physicsNote() const;

 private:
  struct Impl;
  explicit RunStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace recolab::evolution
