// SPDX-License-Identifier: GPL-3.0-or-later
// The study compare view, on a study directory written here with hand-chosen numbers: one table row per
// cell with its levels, runs finished, success, median first generation to goal and final best mean ± sample
// sd; one curve per cell, the mean over its seeds at each generation with a ±sd band (best fitness or the
// population mean); a summary written later shows on refresh; a broken summary or a directory that is not a
// study is an error in the view naming the file; a run in progress is read from its database while it is
// written, and an unreadable database keeps its last good data; run databases compare as cells of their
// own. The main window opens a study directory in this view ("--view study"). With RECOLAB_CLI set, a real
// tiny study run by the CLI is shown too.

#include "study_view.hpp"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <functional>

#include "main_window.hpp"
#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"
#include "support/experiments.hpp"

using namespace recolab;
using recolab::widgets::StudyView;

namespace {

constexpr int kScanTimeoutMs = 10'000;
constexpr int kCliTimeoutMs = 300'000;
constexpr int kRowA = 0, kRowB = 1;

/// A study of two cells (factor "cond": a, b) with seeds 1, 2, 3.
void writeStudy(const QString& dir) {
  const Json study = {
      {"format", "recolab-study"},
      {"version", 1},
      {"name", "synthetic"},
      {"base", {{"preset", "ch4"}}},
      {"budget", {{"generations", 1}}},
      {"seeds", {1, 2, 3}},
      {"factors",
       {{{"name", "cond"},
         {"pointer", "/fitness/name"},
         {"levels", {{{"label", "a"}, {"value", "astar"}}, {{"label", "b"}, {"value", "goal"}}}}}}}};
  writeJsonFile(QDir(dir).filePath(QStringLiteral("study.json")).toStdString(), study);
}

struct Generation {
  double best, mean;
};

/// A finished run's summary with the fields the view reads (docs/studies.md), goal "A".
void writeSummary(const QString& dir, const std::string& cell, int seed, const std::vector<Generation>& gens,
                  double finalBest, std::optional<int> firstGoal) {
  Json generations = Json::array();
  for (std::size_t g = 0; g < gens.size(); ++g)
    generations.push_back({{"generation", g},
                           {"best", gens[g].best},
                           {"mean", gens[g].mean},
                           {"sd", 0.1},
                           {"worst", 0.0},
                           {"diversity", 1.0},
                           {"evaluations", 4},
                           {"invalid", 0}});
  const Json summary = {{"format", "recolab-study-run"},
                        {"version", 1},
                        {"study", "synthetic"},
                        {"cell", cell},
                        {"seed", seed},
                        {"levels", {{"cond", cell}}},
                        {"experiment", {{"goal", "A"}, {"ea", {{"generations", gens.size() - 1}}}}},
                        {"generations", generations},
                        {"success", firstGoal.has_value()},
                        {"firstGenerationToGoal", firstGoal ? Json(*firstGoal) : Json(nullptr)},
                        {"finalBestReachedGoal", firstGoal.has_value()},
                        {"best", {{"id", 1}, {"fitness", finalBest}}}};
  const QString file = QDir(dir).filePath(QStringLiteral("runs/%1-s%2.json").arg(cell.c_str()).arg(seed));
  writeJsonFile(file.toStdString(), summary);
}

/// Cell a: all three seeds finished (finals 1, 2, 3; goal first reached in generations 1, 3, 2). Cell b: seed
/// 1 finished without reaching the goal (final 5).
void writeSyntheticStudy(const QString& dir) {
  QDir(dir).mkpath(QStringLiteral("runs"));
  writeStudy(dir);
  writeSummary(dir, "a", 1, {{0.5, 0.1}, {1.0, 0.4}}, 1.0, 1);
  writeSummary(dir, "a", 2, {{1.0, 0.2}, {2.0, 0.8}}, 2.0, 3);
  writeSummary(dir, "a", 3, {{1.5, 0.3}, {3.0, 1.2}}, 3.0, 2);
  writeSummary(dir, "b", 1, {{4.0, 1.0}, {5.0, 2.0}}, 5.0, std::nullopt);
}

/// Runs `action`, which starts a scan (the view is never shown here, so no timer scans), and waits for it.
void waitForScan(StudyView& view, const std::function<void()>& action) {
  QSignalSpy spy(&view, &StudyView::refreshed);
  action();
  QVERIFY(spy.wait(kScanTimeoutMs));
}

QString text(const StudyView& view, int row, StudyView::Column c) {
  const QTableWidgetItem* item = view.table()->item(row, view.column(c));
  return item ? item->text() : QStringLiteral("<none>");
}

QVector<QPointF> points(const QCPGraph* g) {
  QVector<QPointF> out;
  if (!g) return out;
  for (auto it = g->data()->constBegin(); it != g->data()->constEnd(); ++it)
    out << QPointF(it->key, it->value);
  return out;
}

void comparePoints(const QVector<QPointF>& actual, const QVector<QPointF>& expected) {
  QCOMPARE(actual.size(), expected.size());
  for (qsizetype i = 0; i < actual.size(); ++i) {
    QCOMPARE(actual[i].x(), expected[i].x());
    QVERIFY2(std::abs(actual[i].y() - expected[i].y()) < 1e-12,
             qPrintable(
                 QStringLiteral("point %1: %2, expected %3").arg(i).arg(actual[i].y()).arg(expected[i].y())));
  }
}

evolution::GenerationStats stats(int generation, double best, double mean) {
  evolution::GenerationStats s;
  s.generation = generation;
  s.best = best;
  s.mean = mean;
  return s;
}

/// Commits generation `g` (no robots) to a run database being written.
void commit(evolution::RunStore& store, int g, double best) {
  evolution::RunState state;
  state.generation = g;
  state.rngState = "0";
  store.commitGeneration({}, stats(g, best, best / 2), state);
}

/// The header of a stored run of 5 generations with no goal (its robots and statistics are committed by
/// hand).
evolution::Experiment tinyExperiment() {
  return test::tinyExperiment({.generations = 5});
}

}  // namespace

class StudyViewTest : public QObject {
  Q_OBJECT
 private slots:
  void tableRowsAreTheCellsStatistics() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(view.table()->rowCount(), 2);
    QCOMPARE(view.table()->item(kRowA, 0)->text(), QStringLiteral("a"));
    QCOMPARE(view.table()->item(kRowA, 1)->text(), QStringLiteral("a"));  // the level of factor "cond"
    QCOMPARE(view.table()->horizontalHeaderItem(1)->text(), QStringLiteral("cond"));
    QCOMPARE(text(view, kRowA, StudyView::Runs), QStringLiteral("3/3"));
    QCOMPARE(text(view, kRowA, StudyView::Success), QStringLiteral("3/3"));
    QCOMPARE(text(view, kRowA, StudyView::FirstGoal), QStringLiteral("2"));  // median of 1, 3, 2
    QCOMPARE(text(view, kRowA, StudyView::FinalBest), QStringLiteral("2.00 ± 1.00"));
    QCOMPARE(text(view, kRowA, StudyView::InProgress), QString());
    QCOMPARE(view.table()->item(kRowB, 0)->text(), QStringLiteral("b"));
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("1/3"));
    QCOMPARE(text(view, kRowB, StudyView::Success), QStringLiteral("0/1"));
    QCOMPARE(text(view, kRowB, StudyView::FirstGoal), QStringLiteral("never"));
    QCOMPARE(text(view, kRowB, StudyView::FinalBest), QStringLiteral("5.00"));
    QVERIFY(!view.table()->isColumnHidden(view.column(StudyView::Success)));
  }

  void meanCurveAndBandAreTheSeedsMeanAndSd() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    // Best fitness of cell a: generation 0 {0.5, 1, 1.5}: 1 ± 0.5; generation 1 {1, 2, 3}: 2 ± 1.
    comparePoints(points(view.curveGraph(QStringLiteral("a"))), {{0, 1.0}, {1, 2.0}});
    const auto [high, low] = view.bandGraphs(QStringLiteral("a"));
    comparePoints(points(high), {{0, 1.5}, {1, 3.0}});
    comparePoints(points(low), {{0, 0.5}, {1, 1.0}});
    QCOMPARE(view.curveGraph(QStringLiteral("a"))->name(), QStringLiteral("a (3 runs)"));
    // Cell b has one run: its curve is that run, with no band.
    comparePoints(points(view.curveGraph(QStringLiteral("b"))), {{0, 4.0}, {1, 5.0}});
    comparePoints(points(view.bandGraphs(QStringLiteral("b")).first), {{0, 4.0}, {1, 5.0}});
    QCOMPARE(view.curveGraph(QStringLiteral("b"))->name(), QStringLiteral("b (1 run)"));
    QVERIFY(view.curveGraph(QStringLiteral("a"))->pen().color() !=
            view.curveGraph(QStringLiteral("b"))->pen().color());

    // The population mean: generation 0 {0.1, 0.2, 0.3}: 0.2 ± 0.1; generation 1 {0.4, 0.8, 1.2}: 0.8 ± 0.4.
    view.curveChoice()->setCurrentIndex(1);
    comparePoints(points(view.curveGraph(QStringLiteral("a"))), {{0, 0.2}, {1, 0.8}});
    comparePoints(points(view.bandGraphs(QStringLiteral("a")).first), {{0, 0.3}, {1, 1.2}});
    comparePoints(points(view.bandGraphs(QStringLiteral("a")).second), {{0, 0.1}, {1, 0.4}});
  }

  void refreshShowsANewlyFinishedRun() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("1/3"));
    writeSummary(dir.path(), "b", 2, {{6.0, 1.0}, {7.0, 2.0}}, 7.0, 4);
    waitForScan(view, [&] { view.refresh(); });
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("2/3"));
    QCOMPARE(text(view, kRowB, StudyView::Success), QStringLiteral("1/2"));
    QCOMPARE(text(view, kRowB, StudyView::FirstGoal), QStringLiteral("4"));
    QCOMPARE(text(view, kRowB, StudyView::FinalBest), QStringLiteral("6.00 ± 1.41"));  // 5, 7: sd √2
    comparePoints(points(view.curveGraph(QStringLiteral("b"))), {{0, 5.0}, {1, 6.0}});
    QCOMPARE(view.curveGraph(QStringLiteral("b"))->name(), QStringLiteral("b (2 runs)"));
  }

  void brokenSummaryIsAnErrorNamingTheFile() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    const QString broken = QDir(dir.path()).filePath(QStringLiteral("runs/b-s3.json"));
    QFile f(broken);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"recolab-study-run\", \"cell\": ");
    f.close();
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    QCOMPARE(view.errors().size(), 1);
    QVERIFY2(view.errors().front().contains(QLatin1String("b-s3.json")), qPrintable(view.errors().front()));
    // The rest of the study is shown all the same.
    QCOMPARE(text(view, kRowA, StudyView::Runs), QStringLiteral("3/3"));
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("1/3"));

    // Once the summary is complete, the error goes and the run counts.
    writeSummary(dir.path(), "b", 3, {{1.0, 1.0}}, 1.0, std::nullopt);
    waitForScan(view, [&] { view.refresh(); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("2/3"));

    // A summary of another run in a run's place is an error too.
    QVERIFY(QFile::copy(QDir(dir.path()).filePath(QStringLiteral("runs/a-s1.json")),
                        QDir(dir.path()).filePath(QStringLiteral("runs/b-s2.json"))));
    waitForScan(view, [&] { view.refresh(); });
    QCOMPARE(view.errors().size(), 1);
    QVERIFY2(view.errors().front().contains(QLatin1String("b-s2.json")), qPrintable(view.errors().front()));
  }

  void notAStudyDirectoryIsShownNotThrown() {
    QTemporaryDir dir;
    StudyView view;
    QVERIFY(!view.openStudy(dir.path()));
    QVERIFY(!view.loading());
    QCOMPARE(view.errors().size(), 1);
    QVERIFY2(view.errors().front().contains(dir.path()), qPrintable(view.errors().front()));
    QCOMPARE(view.table()->rowCount(), 0);
    // A broken study file: the error names it.
    QFile f(QDir(dir.path()).filePath(QStringLiteral("study.json")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"recolab-study\", \"seeds\": [");
    f.close();
    QVERIFY(!view.openStudy(dir.path()));
    QVERIFY2(view.errors().front().contains(QLatin1String("study.json")), qPrintable(view.errors().front()));
  }

  void runInProgressIsReadFromItsDatabase() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    QDir(dir.path()).mkpath(QStringLiteral("databases"));
    // Run b-s2 is being written (the store stays open for writing, as the CLI's does).
    const QString db = QDir(dir.path()).filePath(QStringLiteral("databases/b-s2.db"));
    auto store = evolution::RunStore::create(db.toStdString(), tinyExperiment());
    commit(store, 0, 3.0);
    commit(store, 1, 6.0);
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(text(view, kRowB, StudyView::Runs), QStringLiteral("1/3"));
    QCOMPARE(text(view, kRowB, StudyView::InProgress), QStringLiteral("s2 at generation 1 of 5"));
    // Its generations count in the curve: b-s1 has 4, 5; b-s2 3, 6.
    comparePoints(points(view.curveGraph(QStringLiteral("b"))), {{0, 3.5}, {1, 5.5}});

    commit(store, 2, 7.0);
    waitForScan(view, [&] { view.refresh(); });
    QCOMPARE(text(view, kRowB, StudyView::InProgress), QStringLiteral("s2 at generation 2 of 5"));
    comparePoints(points(view.curveGraph(QStringLiteral("b"))), {{0, 3.5}, {1, 5.5}, {2, 7.0}});
  }

  // A cell whose only run is still running has no success rate yet: "—", as for its first goal.
  void aCellWithNoFinishedRunCountsNoSuccessYet() {
    QTemporaryDir dir;
    QDir(dir.path()).mkpath(QStringLiteral("runs"));
    QDir(dir.path()).mkpath(QStringLiteral("databases"));
    writeStudy(dir.path());
    writeSummary(dir.path(), "a", 1, {{0.5, 0.1}, {1.0, 0.4}}, 1.0, 1);
    evolution::Experiment e = tinyExperiment();
    e.goal = "A";  // the default arena's goal
    auto store = evolution::RunStore::create(
        QDir(dir.path()).filePath(QStringLiteral("databases/b-s1.db")).toStdString(), e);
    commit(store, 0, 3.0);
    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(dir.path())); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(text(view, kRowA, StudyView::Success), QStringLiteral("1/1"));
    QVERIFY(text(view, kRowB, StudyView::InProgress).startsWith(QStringLiteral("s1 at generation 0 of ")));
    QCOMPARE(text(view, kRowB, StudyView::Success), QStringLiteral("—"));
    QCOMPARE(text(view, kRowB, StudyView::FirstGoal), QStringLiteral("—"));
  }

  void runDatabasesCompareAsCellsAndKeepTheirLastGoodData() {
    QTemporaryDir dir;
    const QString first = dir.filePath(QStringLiteral("first.db"));
    const QString done = dir.filePath(QStringLiteral("done.db"));
    {
      auto store = evolution::RunStore::create(first.toStdString(), tinyExperiment());
      commit(store, 0, 1.0);
      commit(store, 1, 2.0);
      auto complete = evolution::RunStore::create(done.toStdString(), tinyExperiment());
      for (int g = 0; g <= 5; ++g) commit(complete, g, g);
    }
    StudyView view;
    waitForScan(view, [&] { view.openDatabases({first, done}); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(view.table()->rowCount(), 2);
    QCOMPARE(view.table()->item(0, 0)->text(), QStringLiteral("first"));
    QCOMPARE(text(view, 0, StudyView::Runs), QStringLiteral("0/1"));
    QCOMPARE(text(view, 0, StudyView::InProgress), QStringLiteral("at generation 1 of 5"));
    QCOMPARE(text(view, 1, StudyView::Runs), QStringLiteral("1/1"));
    QCOMPARE(text(view, 1, StudyView::FinalBest), QStringLiteral("5.00"));
    // No goal in these runs: no success columns.
    QVERIFY(view.table()->isColumnHidden(view.column(StudyView::Success)));
    comparePoints(points(view.curveGraph(QStringLiteral("first"))), {{0, 1.0}, {1, 2.0}});

    // A database that cannot be read for a moment (e.g. mid-transaction) keeps what was read before.
    QFile f(first);
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(QByteArray(1000, 'x'));  // not a page multiple: a new size
    f.close();
    waitForScan(view, [&] { view.refresh(); });
    QCOMPARE(text(view, 0, StudyView::InProgress), QStringLiteral("at generation 1 of 5"));
    comparePoints(points(view.curveGraph(QStringLiteral("first"))), {{0, 1.0}, {1, 2.0}});
  }

  void mainWindowOpensAStudyDirectoryInTheStudyView() {
    QTemporaryDir dir;
    writeSyntheticStudy(dir.path());
    recolab::widgets::MainWindow window;
    QStringList reported;
    window.setErrorReporter([&](const QString&, const QString& text) { reported << text; });
    QVERIFY(window.openFile(dir.path()));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), kScanTimeoutMs);
    StudyView* view = window.studyView();
    const auto* tabs = qobject_cast<QTabWidget*>(view->parentWidget()->parentWidget());
    QVERIFY(tabs);
    QCOMPARE(tabs->currentWidget(), view);
    QCOMPARE(text(*view, kRowA, StudyView::Runs), QStringLiteral("3/3"));
    QVERIFY(window.showView(QStringLiteral("arena")));
    QVERIFY(window.showView(QStringLiteral("study")));
    QCOMPARE(tabs->currentWidget(), view);
    // A directory that is not a study is refused, and said why.
    QTemporaryDir empty;
    QVERIFY(!window.openFile(empty.path()));
    QCOMPARE(reported.size(), 1);
    QVERIFY2(reported.front().contains(QLatin1String("study.json")), qPrintable(reported.front()));
  }

  void realStudyRunByTheCli() {
    const QByteArray cli = qgetenv("RECOLAB_CLI");
    if (cli.isEmpty()) QSKIP("set RECOLAB_CLI to the recolab-cli executable to run a real tiny study");
    QTemporaryDir dir;
    const QString studyFile = dir.filePath(QStringLiteral("tiny.json"));
    const Json study = {
        {"format", "recolab-study"},
        {"version", 1},
        {"name", "tiny"},
        {"base", {{"preset", "ch4"}}},
        {"budget", {{"generations", 2}, {"evaluationSeconds", 2}}},
        {"seeds", {1, 2}},
        {"factors",
         {{{"name", "fitness"},
           {"pointer", "/fitness/name"},
           {"levels", {{{"label", "astar"}, {"value", "astar"}}, {{"label", "basic"}, {"value", "goal"}}}}},
          {{"name", "pop"}, {"levels", {{{"label", "p4"}, {"set", {{"/ea/mu", 4}, {"/ea/lambda", 4}}}}}}}}}};
    writeJsonFile(studyFile.toStdString(), study);
    const QString out = dir.filePath(QStringLiteral("out"));
    QProcess process;
    process.start(QString::fromLocal8Bit(cli), {QStringLiteral("study"), studyFile, QStringLiteral("-o"), out,
                                                QStringLiteral("--threads"), QStringLiteral("1")});
    QVERIFY(process.waitForFinished(kCliTimeoutMs));
    QVERIFY2(process.exitCode() == 0, process.readAllStandardError().constData());

    StudyView view;
    waitForScan(view, [&] { QVERIFY(view.openStudy(out)); });
    QVERIFY2(view.errors().isEmpty(), qPrintable(view.errors().join('\n')));
    QCOMPARE(view.table()->rowCount(), 2);
    QCOMPARE(view.table()->item(0, 0)->text(), QStringLiteral("astar-p4"));
    for (int row = 0; row < 2; ++row) {
      QCOMPARE(text(view, row, StudyView::Runs), QStringLiteral("2/2"));
      QVERIFY(text(view, row, StudyView::FinalBest).contains(QStringLiteral(" ± ")));
    }
    QCOMPARE(points(view.curveGraph(QStringLiteral("basic-p4"))).size(), 3);  // generations 0, 1, 2
  }
};

QTEST_MAIN(StudyViewTest)
#include "study_view_test.moc"
