// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Follows a run database that another process (recolab-cli evolve/resume, another workbench) is writing.
// Every poll (1 s by default), on a pool thread: who holds the run's writer lock (RunStore::writerOf, asked
// before reading, so that once the writer is gone the read is final), then the stored generation count; only
// the generations committed since the last poll are read (stats, ranked populations, the new robots). A run
// that went backwards (replaced) or is far ahead is re-read whole. The GUI thread never waits for the file.
//
// Thread contract: call every method from the GUI thread; updated() is emitted on the GUI thread.

#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <memory>
#include <vector>

#include "recolab/evolution/run_store.hpp"
#include "run_controller.hpp"

namespace recolab::widgets {

/// What one poll found.
struct StoredRunUpdate {
  QString file;
  bool writing = false;  ///< a process still holds the writer lock; false: the writer has ended (final)
  QString writer;        ///< its description ("PID 1234: recolab-cli evolve ..."; empty: not recorded yet)
  std::vector<GenerationSnapshotPtr> generations;  ///< generations committed since the last poll, in order
  RunHistoryPtr reload;  ///< set instead of `generations` when the run was re-read whole
  int lastGeneration = -1;
  QString status;  ///< the database's "status" meta entry
  QString error;   ///< the database could not be read this time (empty: it was)
};
using StoredRunUpdatePtr = std::shared_ptr<const StoredRunUpdate>;

class StoredRunWatcher : public QObject {
  Q_OBJECT
 public:
  explicit StoredRunWatcher(QObject* parent = nullptr);

  /// Follows `file`, whose views show the run as `shown` describes it (last generation, next robot id).
  void watch(const QString& file, const evolution::RunState& shown, int intervalMs = kDefaultIntervalMs);
  /// Stops following (a poll in flight is ignored when it returns).
  void stop();
  bool watching() const { return timer_.isActive() || inFlight_; }
  QString file() const { return file_; }

  static constexpr int kDefaultIntervalMs = 1000;
  /// More new generations than this in one poll: the run is re-read whole instead.
  static constexpr int kMaxIncrementalGenerations = 10;

 signals:
  /// A poll found new generations or a change of writer; the last one (writing == false) ends the watch.
  void updated(const recolab::widgets::StoredRunUpdatePtr& update);

 private:
  void poll();
  void onPolled(quint64 session, const StoredRunUpdatePtr& update, int generation, quint64 nextRobotId);

  QTimer timer_;
  QString file_;
  int shownGeneration_ = -1;
  std::uint64_t shownNextRobotId_ = 1;
  QString lastWriter_;
  bool inFlight_ = false;
  quint64 session_ = 0;  // bumped by watch() and stop(): results of an older session are dropped
};

/// One poll of `file` (what StoredRunWatcher runs on its pool thread; exposed for tests). `generation` and
/// `nextRobotId` say what is shown and are updated to what is stored.
StoredRunUpdate pollStoredRun(const QString& file, int& generation, std::uint64_t& nextRobotId);

}  // namespace recolab::widgets
