// SPDX-License-Identifier: GPL-3.0-or-later
// RunController on a tiny experiment (μ = λ = 2, 3 generations, 1 s evaluations): start, pause (no new
// evaluations while paused), resume, stop; the GUI thread's event loop is never blocked for more than
// 100 ms meanwhile; the database after stop is readable and consistent, and continuing it gives the same
// statistics as an uninterrupted run with the same seed; the ETA counts working time only, never paused time.

#include "run_controller.hpp"

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <set>

#include "recolab/evolution/experiment.hpp"
#include "support/experiments.hpp"
#include "support/gui.hpp"

using recolab::widgets::GenerationSnapshotPtr;
using recolab::widgets::RunController;

namespace {

constexpr int kMaxBlockedMs = 100;  // the brief's responsiveness budget for the GUI thread
constexpr int kRunTimeoutMs = 120'000;

recolab::evolution::Experiment tinyExperiment() {
  return recolab::test::tinyExperiment({.seed = 7});  // μ = λ = 2, 3 generations, 1 s evaluations
}

class RunControllerTest : public QObject {
  Q_OBJECT

 private slots:
  void startPauseResumeStopKeepsGuiResponsive() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("run.db"));
    RunController controller;
    controller.setThreads(1);  // leave a core for the GUI thread on small machines
    QSignalSpy progress(&controller, &RunController::progress);
    QSignalSpy generations(&controller, &RunController::generationFinished);
    QSignalSpy finished(&controller, &RunController::finished);
    recolab::test::LatencyProbe probe;

    QString error;
    QVERIFY2(controller.start(tinyExperiment(), db, false, &error), qPrintable(error));
    QVERIFY(!controller.start(tinyExperiment(), db, true, &error));  // one run at a time
    QCOMPARE(controller.state(), RunController::State::Running);

    // Paused: evaluations already running finish, then nothing new starts.
    controller.pause();
    QCOMPARE(controller.state(), RunController::State::Paused);
    QTest::qWait(1500);
    const qsizetype progressWhilePaused = progress.count();
    const qsizetype generationsWhilePaused = generations.count();
    QTest::qWait(1000);
    QCOMPARE(progress.count(), progressWhilePaused);
    QCOMPARE(generations.count(), generationsWhilePaused);
    QVERIFY(finished.isEmpty());

    controller.resumeRun();
    QCOMPARE(controller.state(), RunController::State::Running);
    QTRY_VERIFY_WITH_TIMEOUT(generations.count() >= 1 || !finished.isEmpty(), kRunTimeoutMs);
    controller.stop();
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));
    QCOMPARE(finished.count(), 1);
    QVERIFY2(finished.first().at(1).toString().isEmpty(), qPrintable(finished.first().at(1).toString()));
    const int last = finished.first().at(0).toInt();
    QVERIFY(last >= 0 && last <= 3);
    QCOMPARE(controller.state(), RunController::State::Idle);

    // Snapshots arrive in order, one per committed generation, with the ranked population.
    QCOMPARE(generations.count(), last + 1);
    for (int g = 0; g < generations.count(); ++g) {
      const auto snapshot = generations.at(g).at(0).value<GenerationSnapshotPtr>();
      QCOMPARE(snapshot->stats.generation, g);
      QCOMPARE(snapshot->population.size(), std::size_t{2});
      QVERIFY(snapshot->population[0].result.score.fitness >= snapshot->population[1].result.score.fitness);
      QVERIFY(!snapshot->newRobots.empty());
    }
    QVERIFY(!progress.isEmpty());
    const QList<QVariant> lastProgress = progress.last();
    QVERIFY(lastProgress.at(1).toInt() <= lastProgress.at(2).toInt());  // done ≤ total

    // The database is readable and consistent with what the GUI was told.
    const recolab::widgets::RunHistory history = recolab::widgets::readRunHistory(db);
    QCOMPARE(history.state.generation, last);
    QCOMPARE(static_cast<int>(history.stats.size()), last + 1);
    for (int g = 0; g <= last; ++g) {
      QCOMPARE(history.stats[static_cast<std::size_t>(g)].generation, g);
      QVERIFY(history.stats[static_cast<std::size_t>(g)] ==
              generations.at(g).at(0).value<GenerationSnapshotPtr>()->stats);
    }
    QCOMPARE(history.population.size(), std::size_t{2});
    std::set<std::uint64_t> ids;
    for (const auto& r : history.robots) ids.insert(r.robot.provenance.id);
    for (const auto& r : history.population) QVERIFY(ids.count(r.robot.provenance.id) == 1);
    QVERIFY(history.status == QLatin1String("stopped") || history.status == QLatin1String("finished"));

    qInfo("worst GUI event-loop gap during the run: %lld ms", static_cast<long long>(probe.worstGapMs()));
    QVERIFY2(probe.worstGapMs() < kMaxBlockedMs, "the GUI thread was blocked for too long");
  }

  void continuedRunMatchesUninterruptedRun() {
    QTemporaryDir dir;
    const QString interrupted = dir.filePath(QStringLiteral("interrupted.db"));
    const QString straight = dir.filePath(QStringLiteral("straight.db"));
    RunController controller;
    controller.setThreads(1);

    // Stop right after the first generation, then continue to the end.
    QSignalSpy generations(&controller, &RunController::generationFinished);
    connect(&controller, &RunController::generationFinished, &controller, [&] { controller.stop(); });
    QVERIFY(controller.start(tinyExperiment(), interrupted, false));
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));
    controller.disconnect(&controller);
    const recolab::widgets::RunHistory partial = recolab::widgets::readRunHistory(interrupted);
    QVERIFY(partial.state.generation >= 0);
    QSignalSpy finished(&controller, &RunController::finished);
    QVERIFY(controller.resume(interrupted));
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));
    QCOMPARE(finished.count(), 1);
    QCOMPARE(finished.first().at(0).toInt(), 3);

    QVERIFY(controller.start(tinyExperiment(), straight, false));
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));

    const recolab::widgets::RunHistory a = recolab::widgets::readRunHistory(interrupted);
    const recolab::widgets::RunHistory b = recolab::widgets::readRunHistory(straight);
    QCOMPARE(a.status, QStringLiteral("finished"));
    QCOMPARE(a.stats.size(), std::size_t{4});
    QVERIFY(a.stats == b.stats);  // everything but wall-clock seconds
    QCOMPARE(a.population.size(), b.population.size());
    for (std::size_t i = 0; i < a.population.size(); ++i)
      QVERIFY(a.population[i].robot == b.population[i].robot);
  }

  void etaDoesNotCountPausedTime() {
    QTemporaryDir dir;
    recolab::evolution::Experiment e = tinyExperiment();
    e.ea.generations = 1000;  // far more than it runs
    RunController controller;
    controller.setThreads(1);
    QSignalSpy progress(&controller, &RunController::progress);
    QVERIFY(controller.start(e, dir.filePath(QStringLiteral("eta.db")), false));
    QTRY_VERIFY_WITH_TIMEOUT(progress.count() >= 2, kRunTimeoutMs);
    controller.pause();
    // The evaluations in progress finish; then nothing is working.
    QTest::qWait(1500);
    for (qsizetype n = -1; n != progress.count();) {
      n = progress.count();
      QTest::qWait(700);
    }
    const double before = controller.workingSeconds();
    QTest::qWait(2000);
    const double whilePaused = controller.workingSeconds();
    QVERIFY2(whilePaused - before < 0.1,
             qPrintable(QStringLiteral("paused 2 s counted as %1 s of work").arg(whilePaused - before)));
    controller.resumeRun();
    QTest::qWait(500);
    QVERIFY(controller.workingSeconds() > whilePaused + 0.3);  // working again
    controller.stop();
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));
  }

  void loadReportsHistoryAndBadFiles() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("run.db"));
    RunController controller;
    controller.setThreads(1);
    QVERIFY(controller.start(tinyExperiment(), db, false));
    QVERIFY(controller.waitForFinished(kRunTimeoutMs));
    QSignalSpy loaded(&controller, &RunController::historyLoaded);
    QSignalSpy failed(&controller, &RunController::loadFailed);
    controller.load(db);
    QTRY_COMPARE_WITH_TIMEOUT(loaded.count(), 1, 10000);
    const auto history = loaded.first().at(0).value<recolab::widgets::RunHistoryPtr>();
    QCOMPARE(history->stats.size(), std::size_t{4});
    QCOMPARE(history->experiment.ea.mu, 2);
    controller.load(dir.filePath(QStringLiteral("missing.db")));
    QTRY_COMPARE_WITH_TIMEOUT(failed.count(), 1, 10000);
    QVERIFY(!failed.first().at(1).toString().isEmpty());
  }
};

}  // namespace

QTEST_MAIN(RunControllerTest)
#include "run_controller_test.moc"
