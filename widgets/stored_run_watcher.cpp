// SPDX-License-Identifier: GPL-3.0-or-later
#include "stored_run_watcher.hpp"

#include <QMetaObject>
#include <QPointer>
#include <QThreadPool>
#include <filesystem>

#include "file_paths.hpp"

namespace recolab::widgets {

StoredRunUpdate pollStoredRun(const QString& file, int& generation, std::uint64_t& nextRobotId) {
  StoredRunUpdate u;
  u.file = file;
  const std::filesystem::path path = toPath(file);
  // The lock first: if nobody holds it now, what is read next is the run's final state.
  if (const auto writer = evolution::RunStore::writerOf(path)) {
    u.writing = true;
    u.writer = QString::fromStdString(*writer);
  }
  u.lastGeneration = generation;
  try {
    const evolution::RunStore store = evolution::RunStore::open(path, /*readOnly=*/true);
    // Everything below is read as of this state: later commits may already be visible to the next
    // statements, so rows past it are left for the next poll.
    const evolution::RunState state = store.state();
    u.status = QString::fromStdString(store.meta("status").value_or(""));
    u.lastGeneration = state.generation;
    const int fresh = state.generation - generation;
    if (fresh == 0 && state.nextRobotId == nextRobotId) return u;
    if (fresh < 0 || state.nextRobotId < nextRobotId ||
        fresh > StoredRunWatcher::kMaxIncrementalGenerations) {
      // Replaced by another run, or far ahead: the views are rebuilt from the whole run.
      auto history = std::make_shared<RunHistory>(readRunHistory(store, file));
      history->beingWritten = u.writing;
      history->writer = u.writer;
      u.lastGeneration = history->state.generation;
      generation = history->state.generation;
      nextRobotId = history->state.nextRobotId;
      u.reload = std::move(history);
      return u;
    }
    const std::vector<evolution::GenerationStats> stats = store.stats();
    std::vector<evolution::StoredRobot> newRobots;
    for (std::uint64_t id = nextRobotId; id < state.nextRobotId; ++id)
      if (auto r = store.robot(id)) newRobots.push_back(std::move(*r));
    std::shared_ptr<GenerationSnapshot> first;  // gets every robot new since the last poll
    for (const auto& s : stats) {
      if (s.generation <= generation || s.generation > state.generation) continue;
      auto snapshot = std::make_shared<GenerationSnapshot>();
      snapshot->stats = s;
      snapshot->population = store.population(s.generation);
      if (!first) first = snapshot;
      u.generations.push_back(std::move(snapshot));
    }
    if (first) first->newRobots = std::move(newRobots);
    generation = state.generation;
    nextRobotId = state.nextRobotId;
  } catch (const std::exception& e) {
    u.error = QString::fromStdString(e.what());
  }
  return u;
}

StoredRunWatcher::StoredRunWatcher(QObject* parent) : QObject(parent) {
  qRegisterMetaType<StoredRunUpdatePtr>();
  connect(&timer_, &QTimer::timeout, this, &StoredRunWatcher::poll);
}

void StoredRunWatcher::watch(const QString& file, const evolution::RunState& shown, int intervalMs) {
  ++session_;
  inFlight_ = false;
  file_ = file;
  shownGeneration_ = shown.generation;
  shownNextRobotId_ = shown.nextRobotId;
  lastWriter_.clear();
  timer_.start(intervalMs);
}

void StoredRunWatcher::stop() {
  ++session_;
  inFlight_ = false;
  timer_.stop();
}

void StoredRunWatcher::poll() {
  if (inFlight_) return;  // a slow read (a loaded machine, a long generation): never two at once
  inFlight_ = true;
  QPointer<StoredRunWatcher> self(this);
  const quint64 session = session_;
  QThreadPool::globalInstance()->start(
      [self, session, file = file_, generation = shownGeneration_, next = shownNextRobotId_]() mutable {
        auto update = std::make_shared<const StoredRunUpdate>(pollStoredRun(file, generation, next));
        if (!self) return;
        QMetaObject::invokeMethod(
            self.data(),
            [self, session, update, generation, next] {
              if (self) self->onPolled(session, update, generation, next);
            },
            Qt::QueuedConnection);
      });
}

void StoredRunWatcher::onPolled(quint64 session, const StoredRunUpdatePtr& update, int generation,
                                quint64 nextRobotId) {
  if (session != session_) return;  // stopped, or watching another run since
  inFlight_ = false;
  shownGeneration_ = generation;
  shownNextRobotId_ = nextRobotId;
  const bool changed = !update->generations.empty() || update->reload || !update->error.isEmpty() ||
                       update->writer != lastWriter_ || !update->writing;
  lastWriter_ = update->writer;
  if (!update->writing) stop();  // the writer has ended: this was the final read
  if (changed) emit updated(update);
}

}  // namespace recolab::widgets
