// SPDX-License-Identifier: GPL-3.0-or-later
#include "run_controller.hpp"

#include <QCoreApplication>
#include <QFileInfo>
#include <QMetaObject>
#include <QPointer>
#include <QThreadPool>
#include <algorithm>
#include <filesystem>

#include "file_paths.hpp"
#include "recolab/evolution/executor.hpp"

namespace recolab::widgets {

namespace {

// Values of the database's "status" meta entry written by the GUI.
constexpr const char* kStatusRunning = "running";
constexpr const char* kStatusFinished = "finished";
constexpr const char* kStatusStopped = "stopped";
constexpr const char* kStatusFailed = "failed";

}  // namespace

RunHistory readRunHistory(const QString& dbFile) {
  // The lock first: a run nobody writes when it is asked is read in its final state.
  const std::optional<std::string> writer = evolution::RunStore::writerOf(toPath(dbFile));
  const evolution::RunStore store = evolution::RunStore::open(toPath(dbFile), /*readOnly=*/true);
  RunHistory h = readRunHistory(store, dbFile);
  h.beingWritten = writer.has_value();
  h.writer = QString::fromStdString(writer.value_or(""));
  return h;
}

RunHistory readRunHistory(const evolution::RunStore& store, const QString& dbFile) {
  RunHistory h;
  h.file = dbFile;
  h.experiment = store.experiment();
  h.state = store.state();
  h.stats = store.stats();
  if (h.state.generation >= 0) h.population = store.population(h.state.generation);
  h.robots = store.allRobots();
  // Each generation's best robot's score, looked up among the robots already read (allRobots is in id order).
  const auto scoreOf = [&h](std::uint64_t id) {
    const auto r = std::lower_bound(
        h.robots.begin(), h.robots.end(), id,
        [](const evolution::StoredRobot& a, std::uint64_t v) { return a.robot.provenance.id < v; });
    return r != h.robots.end() && r->robot.provenance.id == id ? r->result.score : fitness::Score{};
  };
  const auto bestIds = store.bestIds();
  h.bestScores.reserve(h.stats.size());
  for (const auto& s : h.stats) {
    const auto best = bestIds.find(s.generation);
    h.bestScores.push_back(best == bestIds.end() ? fitness::Score{} : scoreOf(best->second));
  }
  h.status = QString::fromStdString(store.meta("status").value_or(""));
  h.physicsNotice = QString::fromStdString(store.physicsNotice());
  h.physicsNote = QString::fromStdString(store.physicsNote());
  return h;
}

RunController::RunController(QObject* parent) : QObject(parent) {
  qRegisterMetaType<GenerationSnapshotPtr>();
  qRegisterMetaType<RunHistoryPtr>();
}

RunController::~RunController() {
  if (worker_.joinable()) {
    control_->pause = false;
    control_->stop = true;
    worker_.join();
  }
  // Queued results for this object are dropped by QObject's destructor.
}

bool RunController::start(const evolution::Experiment& experiment, const QString& dbFile, bool overwrite,
                          QString* error) {
  if (active()) {
    if (error) *error = tr("a run is already in progress");
    return false;
  }
  if (!overwrite && QFileInfo::exists(dbFile)) {
    if (error) *error = tr("%1 exists already").arg(dbFile);
    return false;
  }
  untilGeneration_ = experiment.ea.generations;
  lambda_ = experiment.ea.lambda;
  launch(dbFile, experiment, overwrite, untilGeneration_);
  return true;
}

bool RunController::resume(const QString& dbFile, int untilGeneration, QString* error) {
  if (active()) {
    if (error) *error = tr("a run is already in progress");
    return false;
  }
  try {
    // A quick look (experiment and state only) so the ETA knows the goal; the worker opens its own store.
    const evolution::RunStore store = evolution::RunStore::open(toPath(dbFile), /*readOnly=*/true);
    const evolution::Experiment e = store.experiment();
    untilGeneration_ = untilGeneration >= 0 ? untilGeneration : e.ea.generations;
    lambda_ = e.ea.lambda;
  } catch (const Error& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  launch(dbFile, std::nullopt, false, untilGeneration_);
  return true;
}

void RunController::launch(const QString& dbFile, std::optional<evolution::Experiment> fresh, bool overwrite,
                           int until) {
  if (worker_.joinable()) worker_.join();  // a previous run that already ended
  control_ = std::make_unique<evolution::RunControl>();
  file_ = dbFile;
  doneBefore_ = 0;
  pausedMs_ = 0;
  clock_.start();
  setState(State::Running);
  if (fresh) emit runStarted(dbFile, *fresh);

  evolution::RunControl* control = control_.get();
  const int threads = threads_;
  worker_ = std::thread([this, control, threads, until, overwrite, fresh = std::move(fresh),
                         path = toPath(dbFile)]() {
    // Everything below runs on the worker; results reach the GUI thread through queued invocations.
    const auto post = [this](auto f) { QMetaObject::invokeMethod(this, std::move(f), Qt::QueuedConnection); };
    int last = -1;
    QString error;
    try {
      evolution::RunStore store =
          fresh ? evolution::RunStore::create(path, *fresh, overwrite) : evolution::RunStore::open(path);
      if (!fresh) {
        // The views show the whole run, as opening it does, before the continued generations arrive.
        RunHistoryPtr history =
            std::make_shared<const RunHistory>(readRunHistory(store, QString::fromStdString(path.string())));
        post([this, history] { emit runContinued(history); });
      }
      store.setMeta("status", kStatusRunning);
      std::unique_ptr<evolution::Executor> executor = evolution::makeThreadExecutor(threads);
      evolution::Evolver evolver(store, *executor);
      std::uint64_t seenNextId = store.state().nextRobotId;
      evolution::RunCallbacks callbacks;
      // onProgress may be called from any executor thread: only post, never touch shared state.
      callbacks.onProgress = [this](int generation, int done, int total) {
        QMetaObject::invokeMethod(
            this, [this, generation, done, total] { onProgress(generation, done, total); },
            Qt::QueuedConnection);
      };
      callbacks.onGeneration = [&, post](const evolution::GenerationStats& stats,
                                         const std::vector<evolution::StoredRobot>& population) {
        auto snapshot = std::make_shared<GenerationSnapshot>();
        snapshot->stats = stats;
        snapshot->population = population;
        const std::uint64_t next = store.state().nextRobotId;  // committed: same thread as the evolver
        for (std::uint64_t id = seenNextId; id < next; ++id)
          if (auto r = store.robot(id)) snapshot->newRobots.push_back(std::move(*r));
        seenNextId = next;
        GenerationSnapshotPtr ptr = std::move(snapshot);
        post([this, ptr] { onGeneration(ptr); });
      };
      last = evolver.run(until, control, callbacks);
      store.setMeta("status", control->stop ? kStatusStopped : kStatusFinished);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
      try {
        evolution::RunStore::open(path).setMeta("status", kStatusFailed);
      } catch (const std::exception&) {
        // The database could not be created or opened at all: nothing to mark.
      }
    }
    post([this, last, error] { onFinished(last, error); });
  });
}

void RunController::pause() {
  if (state_ != State::Running) return;
  control_->pause = true;
  pauseClock_.start();
  setState(State::Paused);
}

void RunController::resumeRun() {
  if (state_ != State::Paused) return;
  control_->pause = false;
  pausedMs_ += pauseClock_.elapsed();
  setState(State::Running);
}

double RunController::workingSeconds() const {
  if (!clock_.isValid()) return 0.0;
  const qint64 paused = pausedMs_ + (state_ == State::Paused ? pauseClock_.elapsed() : 0);
  return static_cast<double>(std::max<qint64>(0, clock_.elapsed() - paused)) / 1000.0;
}

void RunController::stop() {
  if (state_ != State::Running && state_ != State::Paused) return;
  control_->stop = true;
  control_->pause = false;  // a paused executor must wake up to see the stop
  if (state_ == State::Paused) pausedMs_ += pauseClock_.elapsed();
  setState(State::Stopping);
}

bool RunController::waitForFinished(int milliseconds) {
  QElapsedTimer timer;
  timer.start();
  while (active()) {
    if (timer.elapsed() > milliseconds) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
  }
  return true;
}

void RunController::load(const QString& dbFile) {
  // A short-lived pool task; the result is posted back to this object, which must outlive it (the pool is
  // waited for in main() and tests, and a QPointer guards against a destroyed controller).
  QPointer<RunController> self(this);
  QThreadPool::globalInstance()->start([self, dbFile] {
    RunHistoryPtr history;
    QString error;
    try {
      history = std::make_shared<const RunHistory>(readRunHistory(dbFile));
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    if (!self) return;
    QMetaObject::invokeMethod(
        self.data(),
        [self, dbFile, history, error] {
          if (!self) return;
          if (history)
            emit self->historyLoaded(history);
          else
            emit self->loadFailed(dbFile, error);
        },
        Qt::QueuedConnection);
  });
}

void RunController::setState(State s) {
  if (s == state_) return;
  state_ = s;
  emit stateChanged(s);
}

void RunController::onProgress(int generation, int done, int total) {
  // An evaluation that finishes after a pause was work: the paused time starts after it.
  if (state_ == State::Paused) pauseClock_.restart();
  // ETA: the mean working time per evaluation so far this session, times the evaluations left.
  const long long doneNow = doneBefore_ + done;
  const long long left =
      (total - done) + static_cast<long long>(std::max(0, untilGeneration_ - generation)) * lambda_;
  const double eta =
      doneNow > 0 ? workingSeconds() / static_cast<double>(doneNow) * static_cast<double>(left) : -1.0;
  emit progress(generation, done, total, eta);
}

void RunController::onGeneration(const GenerationSnapshotPtr& snapshot) {
  doneBefore_ += snapshot->stats.evaluations;
  emit generationFinished(snapshot);
}

void RunController::onFinished(int lastGeneration, const QString& error) {
  if (worker_.joinable()) worker_.join();  // it has returned: this is immediate
  setState(State::Idle);
  emit finished(lastGeneration, error);
}

}  // namespace recolab::widgets
