// SPDX-License-Identifier: GPL-3.0-or-later
// Opening a run database that another process is still writing, as File > Open does: the run bar says who
// writes it (PID and command), "Continue stored run" is disabled and says why, and the views (generation
// table, fitness plot, population table, genealogy) follow the generations as the writer commits them,
// keeping the selected robot. Once the writer has ended the views hold the whole run, the status says
// finished (interrupted if the writer was killed) and Continue / Extend are offered, and work, as for any
// stored run. Two writers: a real `recolab-cli evolve` child (held
// still with SIGSTOP where the test must look at a known generation, or killed to leave an interrupted run),
// and an evolver on a thread of this process that commits one generation each time the test lets it.

#include <signal.h>
#include <sys/types.h>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QProcess>
#include <QPushButton>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "fitness_plot.hpp"
#include "genealogy_view.hpp"
#include "generation_table.hpp"
#include "main_window.hpp"
#include "population_table.hpp"
#include "recolab/evolution/evolver.hpp"
#include "recolab/evolution/executor.hpp"
#include "recolab/evolution/run_store.hpp"
#include "run_panel.hpp"
#include "stored_run_watcher.hpp"
#include "support/experiments.hpp"
#include "support/gui.hpp"

using recolab::widgets::MainWindow;

namespace {

constexpr int kRunTimeoutMs = 300'000;    // a whole tiny run on a loaded 2-core machine
constexpr int kFollowTimeoutMs = 60'000;  // one poll (1 s) and one generation read, loaded machine
// Following the run must not freeze the GUI thread. Reading it happens on a worker; what is left is the
// views' own work, as during a run of the workbench's own. The longest gap measured on the shared 2-core
// development machine was 90-140 ms (230 ms with a 2-thread run beside it), when the run reached its planned
// generations and "Extend to" appeared (the run bar is laid out again and the window redrawn). The bound is
// a freeze anyone would notice, with room for a busy CI machine.
constexpr int kMaxBlockedMs = 500;
constexpr int kSettleMs = 200;  // for the window's first paint

recolab::evolution::Experiment tinyExperiment(int generations) {
  return recolab::test::tinyExperiment({.name = "live", .generations = generations});
}

/// For a recolab-cli child: generations long enough (about 0.4 s on one idle core) for the test to hold the
/// writer still (SIGSTOP) within a generation of the one it waited for.
recolab::evolution::Experiment cliExperiment(int generations) {
  recolab::evolution::Experiment e = tinyExperiment(generations);
  e.ea.mu = 10;
  e.ea.lambda = 10;
  e.sim.seconds = 30.0;
  return e;
}

/// The last complete generation stored in `db` (-2 while it cannot be read yet, e.g. being created).
int storedGeneration(const QString& db) {
  try {
    return recolab::evolution::RunStore::open(db.toStdString(), /*readOnly=*/true).state().generation;
  } catch (const std::exception&) {
    return -2;
  }
}

/// Starts `recolab-cli evolve` (the built one beside this test) writing NAME.db in `dir` for `generations`,
/// waits for its first generation and holds it still there (SIGSTOP), so that it is certainly writing.
/// Returns an empty string, with `db` set, or what went wrong.
QString startHeldCliWriter(QProcess& writer, const QTemporaryDir& dir, const QString& name, int generations,
                           QString& db) {
  const QString cli =
      QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("../app/recolab-cli"));
  if (!QFileInfo::exists(cli))
    return QStringLiteral("build the 'recolab-cli' target before running this test");
  const QString experiment = dir.filePath(name + QStringLiteral(".json"));
  recolab::evolution::saveExperiment(experiment.toStdString(), cliExperiment(generations));
  db = dir.filePath(name + QStringLiteral(".db"));
  writer.start(cli, {QStringLiteral("evolve"), experiment, QStringLiteral("-o"), db,
                     QStringLiteral("--threads"), QStringLiteral("1")});
  if (!writer.waitForStarted()) return QStringLiteral("cannot start ") + cli;
  QElapsedTimer clock;
  clock.start();
  while (storedGeneration(db) < 0) {
    if (clock.elapsed() > kRunTimeoutMs) return QStringLiteral("the writer stored no generation in time");
    QTest::qWait(20);
  }
  if (::kill(static_cast<pid_t>(writer.processId()), SIGSTOP) != 0)
    return QStringLiteral("cannot stop the writer");
  return {};
}

QString status(const MainWindow& w) {
  return w.runPanel()->statusText();
}

class LiveStoredRunTest : public QObject {
  Q_OBJECT

 private slots:
  void followsARecolabCliEvolveUntilItEnds() {
    QTemporaryDir dir;
    constexpr int kGenerations = 10;
    QProcess writer;
    QString db;
    // Held still after its first generation, so that it is certainly writing when the window opens it.
    const QString started = startHeldCliWriter(writer, dir, QStringLiteral("live"), kGenerations, db);
    QVERIFY2(started.isEmpty(), qPrintable(started));
    const auto pid = static_cast<pid_t>(writer.processId());
    const auto holder = recolab::evolution::RunStore::writerOf(db.toStdString());
    QVERIFY(holder.has_value());
    QVERIFY2(QString::fromStdString(*holder).startsWith(QStringLiteral("PID %1: ").arg(pid)),
             holder->c_str());
    const int first = storedGeneration(db);

    MainWindow window;
    window.setErrorReporter([](const QString& title, const QString& text) {
      QFAIL(qPrintable(title + QStringLiteral(": ") + text));
    });
    window.show();
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), kFollowTimeoutMs);
    const QString expected = QStringLiteral("being written by PID %1 (recolab-cli evolve").arg(pid);
    QVERIFY2(status(window).contains(expected), qPrintable(status(window)));
    QVERIFY2(status(window).contains(QStringLiteral("generation %1 of %2").arg(first).arg(kGenerations)),
             qPrintable(status(window)));
    QPushButton* cont = window.runPanel()->continueButton();
    QVERIFY(!cont->isEnabled());
    QVERIFY2(cont->toolTip().contains(QStringLiteral("Another process is writing this run (PID %1").arg(pid)),
             qPrintable(cont->toolTip()));
    QCOMPARE(window.generationTable()->rowCount(), first + 1);
    QCOMPARE(window.fitnessPlot()->generationCount(), first + 1);
    QVERIFY(window.storedRunWatcher()->watching());
    // Opening it left the writer's lock file as it was.
    QCOMPARE(QString::fromStdString(*recolab::evolution::RunStore::writerOf(db.toStdString())),
             QString::fromStdString(*holder));

    // The user picks a robot that is not the best one; following the run must not lose it.
    QVERIFY(window.populationTable()->population().size() >= 2);
    const quint64 picked = window.populationTable()->population()[1].robot.provenance.id;
    window.selectRobot(picked);
    QCOMPARE(window.selectedRobot(), picked);

    // It goes on: held again as soon as one more generation is stored, so it is still writing.
    QCOMPARE(::kill(pid, SIGCONT), 0);
    QTRY_VERIFY_WITH_TIMEOUT(storedGeneration(db) > first, kRunTimeoutMs);
    QCOMPARE(::kill(pid, SIGSTOP), 0);
    const int second = storedGeneration(db);
    QVERIFY2(second < kGenerations, "the run ended before the test could hold it; make it longer");
    QTRY_VERIFY_WITH_TIMEOUT(window.generationTable()->rowCount() == second + 1, kFollowTimeoutMs);
    QCOMPARE(window.fitnessPlot()->generationCount(), second + 1);
    QVERIFY2(window.genealogyView()->statsText().startsWith(QStringLiteral("Generation %1:").arg(second)),
             qPrintable(window.genealogyView()->statsText()));
    QTRY_VERIFY_WITH_TIMEOUT(
        status(window).contains(QStringLiteral("generation %1 of %2").arg(second).arg(kGenerations)),
        kFollowTimeoutMs);
    QVERIFY2(status(window).contains(expected), qPrintable(status(window)));
    QVERIFY(!cont->isEnabled());
    QCOMPARE(window.selectedRobot(), picked);
    // The population table shows the newest stored generation, ranked as stored.
    const auto stored =
        recolab::evolution::RunStore::open(db.toStdString(), /*readOnly=*/true).population(second);
    QCOMPARE(window.populationTable()->population().size(), stored.size());
    for (std::size_t i = 0; i < stored.size(); ++i)
      QCOMPARE(window.populationTable()->population()[i].robot.provenance.id, stored[i].robot.provenance.id);

    // To its end: the final refresh shows the whole run, finished, and it can be extended.
    QCOMPARE(::kill(pid, SIGCONT), 0);
    QVERIFY(writer.waitForFinished(kRunTimeoutMs));
    QVERIFY2(writer.exitCode() == 0, writer.readAllStandardError().constData());
    QTRY_VERIFY_WITH_TIMEOUT(!window.storedRunWatcher()->watching(), kFollowTimeoutMs);
    QVERIFY2(status(window).contains(QStringLiteral("finished after generation %1").arg(kGenerations)),
             qPrintable(status(window)));
    QCOMPARE(window.generationTable()->rowCount(), kGenerations + 1);
    QCOMPARE(window.fitnessPlot()->generationCount(), kGenerations + 1);
    QVERIFY(cont->isEnabled());
    QCOMPARE(cont->text(), QStringLiteral("Extend to"));
    QVERIFY(window.runPanel()->extendSpin()->isEnabled());
    QVERIFY(!cont->toolTip().contains(QStringLiteral("Another process")));
    QCOMPARE(window.selectedRobot(), picked);
    QVERIFY(!QFileInfo::exists(db + QStringLiteral(".lock")));  // the writer removed it; nobody made another
  }

  void followsAWriterOfThisProcessGenerationByGeneration() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("thread.db"));
    constexpr int kGenerations = 3;
    // The writer commits a generation, then waits until the test allows the next one.
    std::mutex mutex;
    std::condition_variable cv;
    int allowed = 0;  // the last generation the writer may commit
    std::atomic<int> committed{-1};
    std::atomic<bool> done{false};
    std::thread thread([&] {
      recolab::evolution::RunStore store =
          recolab::evolution::RunStore::create(db.toStdString(), tinyExperiment(kGenerations));
      store.setMeta("status", "running");
      const auto executor = recolab::evolution::makeThreadExecutor(1);
      recolab::evolution::Evolver evolver(store, *executor);
      recolab::evolution::RunCallbacks callbacks;
      callbacks.onGeneration = [&](const recolab::evolution::GenerationStats& s, const auto&) {
        committed = s.generation;
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return allowed > s.generation; });
      };
      evolver.run(kGenerations, nullptr, callbacks);
      store.setMeta("status", "finished");
      done = true;
    });
    const auto allow = [&](int generation) {
      {
        const std::lock_guard<std::mutex> lock(mutex);
        allowed = generation;
      }
      cv.notify_all();
    };
    // Should a check fail on the way, the writer is let run to its end and joined.
    struct Joiner {
      std::function<void()> finish;
      ~Joiner() { finish(); }
    } joiner{[&] {
      allow(kGenerations + 1);
      if (thread.joinable()) thread.join();
    }};
    QTRY_VERIFY_WITH_TIMEOUT(committed == 0, kRunTimeoutMs);

    MainWindow window;
    window.show();
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), kFollowTimeoutMs);
    const QString expected =
        QStringLiteral("being written by PID %1").arg(QCoreApplication::applicationPid());
    QVERIFY2(status(window).contains(expected), qPrintable(status(window)));
    QVERIFY2(status(window).contains(QStringLiteral("generation 0 of 3")), qPrintable(status(window)));
    QVERIFY(!window.runPanel()->continueButton()->isEnabled());
    QCOMPARE(window.generationTable()->rowCount(), 1);
    const quint64 picked = window.populationTable()->population().back().robot.provenance.id;
    window.selectRobot(picked);
    // Measured from when the window has been drawn (its first paint is not following the run).
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::qWait(kSettleMs);
    const recolab::test::LatencyProbe probe;

    // Each generation the writer commits reaches the views while it still writes.
    for (int g = 1; g <= kGenerations; ++g) {
      allow(g);
      QTRY_VERIFY_WITH_TIMEOUT(window.generationTable()->rowCount() == g + 1, kFollowTimeoutMs);
      QCOMPARE(window.fitnessPlot()->generationCount(), g + 1);
      QVERIFY(window.genealogyView()->statsText().startsWith(QStringLiteral("Generation %1:").arg(g)));
      QTRY_VERIFY_WITH_TIMEOUT(status(window).contains(QStringLiteral("generation %1 of 3").arg(g)),
                               kFollowTimeoutMs);
      QVERIFY2(status(window).contains(expected), qPrintable(status(window)));
      QVERIFY(!window.runPanel()->continueButton()->isEnabled());
      QCOMPARE(window.selectedRobot(), picked);
    }
    allow(kGenerations + 1);  // the last callback returns; the writer marks the run finished and closes it
    QTRY_VERIFY_WITH_TIMEOUT(done.load(), kRunTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(status(window).contains(QStringLiteral("finished after generation 3")),
                             kFollowTimeoutMs);
    qInfo("longest GUI event-loop gap while following the run: %lld ms", probe.worstGapMs());
    QVERIFY2(probe.worstGapMs() <= kMaxBlockedMs, qPrintable(QString::number(probe.worstGapMs())));
    QVERIFY(!window.storedRunWatcher()->watching());
    QVERIFY(window.runPanel()->continueButton()->isEnabled());
    QVERIFY(window.runPanel()->extendSpin()->isEnabled());
    QCOMPARE(window.generationTable()->rowCount(), kGenerations + 1);
    QCOMPARE(window.selectedRobot(), picked);

    // Extended from the workbench now that nobody else writes it: its own run appends to the same views.
    window.controller().setThreads(1);
    window.runPanel()->extendSpin()->setValue(kGenerations + 2);
    window.runPanel()->continueButton()->click();
    QVERIFY2(!status(window).startsWith(QStringLiteral("cannot continue")), qPrintable(status(window)));
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    QVERIFY2(status(window).contains(QStringLiteral("ended after generation %1").arg(kGenerations + 2)),
             qPrintable(status(window)));
    QCOMPARE(window.generationTable()->rowCount(), kGenerations + 3);
  }

  void aWriterKilledMidRunLeavesAnInterruptedRun() {
    QTemporaryDir dir;
    constexpr int kGenerations = 10;
    QProcess writer;
    QString db;
    const QString started = startHeldCliWriter(writer, dir, QStringLiteral("killed"), kGenerations, db);
    QVERIFY2(started.isEmpty(), qPrintable(started));
    const auto pid = static_cast<pid_t>(writer.processId());
    const int last = storedGeneration(db);

    MainWindow window;
    window.show();
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), kFollowTimeoutMs);
    QVERIFY2(status(window).contains(QStringLiteral("being written by PID %1").arg(pid)),
             qPrintable(status(window)));
    QVERIFY(!window.runPanel()->continueButton()->isEnabled());

    // Killed: the kernel drops its lock; the run is what it stored, marked "running" by nobody.
    writer.kill();
    QVERIFY(writer.waitForFinished(kFollowTimeoutMs));
    QTRY_VERIFY_WITH_TIMEOUT(!window.storedRunWatcher()->watching(), kFollowTimeoutMs);
    QVERIFY2(status(window).contains(
                 QStringLiteral("interrupted after generation %1 of %2").arg(last).arg(kGenerations)),
             qPrintable(status(window)));
    QVERIFY(!status(window).contains(QStringLiteral("being written")));
    QCOMPARE(window.generationTable()->rowCount(), last + 1);
    QVERIFY(window.runPanel()->continueButton()->isEnabled());
    QCOMPARE(window.runPanel()->continueButton()->text(), QStringLiteral("Continue stored run"));
  }

  // A poll hands every robot stored since the last one to the first new generation it reports, and none
  // to the later ones, whatever the number of generations it catches up on.
  void aPollGivesTheNewRobotsToItsFirstGeneration() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("poll.db"));
    constexpr int kGenerations = 3;
    std::size_t stored = 0;
    {
      recolab::evolution::RunStore store =
          recolab::evolution::RunStore::create(db.toStdString(), tinyExperiment(kGenerations));
      const auto executor = recolab::evolution::makeThreadExecutor(1);
      recolab::evolution::Evolver evolver(store, *executor);
      evolver.run(kGenerations, nullptr, {});
      for (std::uint64_t id = 0; id < store.state().nextRobotId; ++id) stored += store.robot(id) ? 1 : 0;
    }
    QVERIFY(stored > 0);
    int generation = 0;
    std::uint64_t nextRobotId = 0;
    const recolab::widgets::StoredRunUpdate u = recolab::widgets::pollStoredRun(db, generation, nextRobotId);
    QVERIFY2(u.error.isEmpty(), qPrintable(u.error));
    QVERIFY(!u.reload);
    QCOMPARE(u.generations.size(), std::size_t{kGenerations});
    QCOMPARE(u.generations.front()->stats.generation, 1);
    QCOMPARE(u.generations.front()->newRobots.size(), stored);
    for (std::size_t g = 1; g < u.generations.size(); ++g) QVERIFY(u.generations[g]->newRobots.empty());
    QCOMPARE(generation, kGenerations);
    // Nothing new: the next poll reports no generation.
    const recolab::widgets::StoredRunUpdate again =
        recolab::widgets::pollStoredRun(db, generation, nextRobotId);
    QVERIFY(again.generations.empty());
    QVERIFY(!again.reload);
  }

  void aStaleLockFileNamesNoWriter() {
    // A lock file left by a writer that died (kill -9 leaves it, unlocked) names nobody, and asking leaves
    // it.
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("killed.db"));
    QVERIFY(!recolab::evolution::RunStore::writerOf(db.toStdString()));
    QFile stale(db + QStringLiteral(".lock"));
    QVERIFY(stale.open(QIODevice::WriteOnly));
    stale.write("PID 1: recolab-cli evolve -o killed.db\n");
    stale.close();
    QVERIFY(!recolab::evolution::RunStore::writerOf(db.toStdString()));
    QVERIFY(stale.open(QIODevice::ReadOnly));
    QCOMPARE(stale.readAll(), QByteArray("PID 1: recolab-cli evolve -o killed.db\n"));
    QVERIFY(!QFileInfo::exists(db));
  }
};

}  // namespace

QTEST_MAIN(LiveStoredRunTest)
#include "live_stored_run_test.moc"
