// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Runs evolution off the GUI thread. A RunController owns one worker thread that drives an Evolver with a
// thread executor and writes the run database; it reports back with queued signals carrying immutable
// snapshots, so the GUI never touches an object the worker is using. It also loads run databases (history,
// population, genealogy) on a worker, for finished or killed runs.
//
// Thread contract: call every method from the GUI thread; every signal is emitted on the GUI thread.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/experiment.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::widgets {

/// One committed generation, as the GUI sees it.
struct GenerationSnapshot {
  evolution::GenerationStats stats;
  std::vector<evolution::StoredRobot> population;  ///< ranked, best first
  std::vector<evolution::StoredRobot> newRobots;   ///< every robot created in this generation (for genealogy)
};
using GenerationSnapshotPtr = std::shared_ptr<const GenerationSnapshot>;

/// Everything a run database holds that the views show.
struct RunHistory {
  QString file;
  evolution::Experiment experiment;
  evolution::RunState state;
  std::vector<evolution::GenerationStats> stats;
  std::vector<evolution::StoredRobot> population;  ///< of the last complete generation
  std::vector<fitness::Score> bestScores;      ///< per entry of `stats`: the score of that generation's best
  std::vector<evolution::StoredRobot> robots;  ///< all robots (genealogy)
  QString status;                              ///< the database's "status" (running, finished, stopped…)
  QString physicsNotice;  ///< non-empty if the run was computed with other physics (RunStore::physicsNotice)
  QString
      physicsNote;  ///< non-empty for an earlier revision this build still computes (RunStore::physicsNote)
  /// Another process held the run's writer lock when it was read (asked before reading): more generations
  /// are coming (StoredRunWatcher follows them). `writer` is its description (RunStore::writerOf).
  bool beingWritten = false;
  QString writer;
};
using RunHistoryPtr = std::shared_ptr<const RunHistory>;

class RunController : public QObject {
  Q_OBJECT
 public:
  enum class State { Idle, Running, Paused, Stopping };
  Q_ENUM(State)

  explicit RunController(QObject* parent = nullptr);
  /// Stops a run in progress and waits for it: the database keeps its last complete generation.
  ~RunController() override;

  /// Starts a new run of `experiment` writing `dbFile` (refused if it exists and !overwrite).
  bool start(const evolution::Experiment& experiment, const QString& dbFile, bool overwrite,
             QString* error = nullptr);
  /// Continues the run in `dbFile` up to `untilGeneration` (-1: the experiment's generation count; larger
  /// extends a finished run). runContinued() brings the run's whole history first, then generations follow.
  bool resume(const QString& dbFile, int untilGeneration = -1, QString* error = nullptr);
  /// Executors finish the evaluations in progress, then wait.
  void pause();
  void resumeRun();
  /// No new evaluations; the unfinished generation is discarded. finished() follows.
  void stop();
  /// Blocks until the worker has ended (for shutdown and tests); false on timeout.
  bool waitForFinished(int milliseconds);

  /// Reads a run database on a worker; historyLoaded or loadFailed follows.
  void load(const QString& dbFile);

  State state() const { return state_; }
  /// The generation the current (or last) run goes to.
  int targetGeneration() const { return untilGeneration_; }
  /// Wall-clock seconds this run has been working (paused time excluded): the base of the ETA.
  double workingSeconds() const;
  bool active() const { return state_ != State::Idle; }
  QString file() const { return file_; }
  /// Worker threads for evaluations (0 = all cores).
  void setThreads(int threads) { threads_ = threads; }

 signals:
  void stateChanged(recolab::widgets::RunController::State state);
  /// A new run started (its views start empty).
  void runStarted(const QString& file, const recolab::evolution::Experiment& experiment);
  /// A stored run is being continued: everything it holds so far, before its next generation.
  void runContinued(const recolab::widgets::RunHistoryPtr& history);
  void generationFinished(const recolab::widgets::GenerationSnapshotPtr& snapshot);
  /// Evaluations done of `total` in `generation`; ETA of the whole run in seconds (< 0: unknown yet).
  void progress(int generation, int done, int total, double etaSeconds);
  /// The run ended: completed, stopped or failed (`error` non-empty).
  void finished(int lastGeneration, const QString& error);
  void historyLoaded(const recolab::widgets::RunHistoryPtr& history);
  void loadFailed(const QString& file, const QString& error);

 private:
  void launch(const QString& dbFile, std::optional<evolution::Experiment> fresh, bool overwrite, int until);
  void setState(State s);
  void onProgress(int generation, int done, int total);
  void onGeneration(const GenerationSnapshotPtr& snapshot);
  void onFinished(int lastGeneration, const QString& error);

  State state_ = State::Idle;
  QString file_;
  int threads_ = 0;
  std::thread worker_;
  std::unique_ptr<evolution::RunControl> control_;  // shared with the worker; replaced per run

  // ETA bookkeeping (GUI thread): evaluations done this session and what remains. Paused time is not
  // working time: it runs from the pause, or from the last evaluation that finished after it, to the resume.
  QElapsedTimer clock_;
  QElapsedTimer pauseClock_;
  qint64 pausedMs_ = 0;
  int untilGeneration_ = 0;
  int lambda_ = 0;
  long long doneBefore_ = 0;  // evaluations in generations completed this session
};

/// Reads everything RunHistory holds (used by load(); exposed for headless tools and tests), and whether
/// another process is writing the run.
RunHistory readRunHistory(const QString& dbFile);
/// The same from a store already open (`dbFile` names it in the history).
RunHistory readRunHistory(const evolution::RunStore& store, const QString& dbFile);

}  // namespace recolab::widgets
