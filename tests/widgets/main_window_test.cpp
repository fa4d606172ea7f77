// SPDX-License-Identifier: GPL-3.0-or-later
// The main window: a run started from the run panel fills the population and generation tables; selecting
// a robot reaches the inspector; closing during a run asks, then stops cleanly and leaves a readable
// database; opening that database shows its history; an arena file opens in the arena editor and a JSON file
// that is neither an experiment nor an arena is refused; `recolab --screenshot` writes a PNG with real
// content. Clicking a genealogy node selects that robot in every view (table, inspector, 3D replay);
// continuing a stopped run keeps its whole history in every view, as reopening it shows; a finished run is
// extended instead of blanked; the run bar describes the run database just opened. A robot's context menu
// in the population table or the genealogy compares it in the 3D replay (named in the legend) and removes
// it again.

#include "main_window.hpp"

#include <qcustomplot.h>

#include <QCoreApplication>
#include <QDir>
#include <QGraphicsView>
#include <QImage>
#include <QMenu>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <set>

#include "arena_editor.hpp"
#include "fitness_plot.hpp"
#include "genealogy_view.hpp"
#include "generation_table.hpp"
#include "parameter_editor.hpp"
#include "population_table.hpp"
#include "recolab/evolution/run_store.hpp"
#include "replay_panel.hpp"
#include "robot_inspector.hpp"
#include "robot_view_3d.hpp"
#include "run_panel.hpp"
#include "support/experiments.hpp"
#include "support/gui.hpp"

using recolab::widgets::MainWindow;

namespace {

constexpr int kRunTimeoutMs = 120'000;
constexpr int kMinColours = 16;  // a rendered window has many shades; a blank or failed grab has a few

recolab::evolution::Experiment tinyExperiment(int generations) {
  return recolab::test::tinyExperiment({.seed = 11, .mu = 3, .lambda = 3, .generations = generations});
}

/// Runs `experiment` to its end into `db` (on a RunController, as the GUI does).
void runToEnd(const recolab::evolution::Experiment& experiment, const QString& db) {
  recolab::widgets::RunController controller;
  controller.setThreads(1);
  QVERIFY(controller.start(experiment, db, false));
  QVERIFY(controller.waitForFinished(kRunTimeoutMs));
}

/// Scrolls genealogy node `id` into view if needed; its viewport position.
QPoint reveal(recolab::widgets::GenealogyView& view, quint64 id) {
  QGraphicsView* g = view.graphicsView();
  if (!g->viewport()->rect().adjusted(15, 15, -15, -15).contains(view.nodeViewportPosition(id)))
    g->centerOn(g->mapToScene(view.nodeViewportPosition(id)));
  return view.nodeViewportPosition(id);
}

/// Right-clicks `widget` at `position` (through the window system, so the press and the context menu
/// event arrive as from a real mouse) and chooses the menu entry starting with `prefix`; returns the texts
/// of the menu's entries (empty if no menu opened).
QStringList chooseFromContextMenu(QWidget* widget, const QPoint& position, const QString& prefix) {
  QStringList entries;
  QTimer poll;  // the menu runs its own event loop: choose from inside it
  QObject::connect(&poll, &QTimer::timeout, [&] {
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (!menu) return;
    poll.stop();
    QAction* chosen = nullptr;
    for (QAction* a : menu->actions()) {
      entries << a->text();
      if (a->text().startsWith(prefix) && a->isEnabled()) chosen = a;
    }
    menu->close();
    if (chosen) chosen->trigger();
  });
  poll.start(20);
  QTest::mouseClick(widget->window()->windowHandle(), Qt::RightButton, {},
                    widget->mapTo(widget->window(), position));
  return entries;
}

/// The id of the row the population table highlights, 0 if none.
quint64 highlightedRow(const recolab::widgets::PopulationTable& table) {
  const auto items = table.table()->selectedItems();
  if (items.isEmpty()) return 0;
  return table.table()->item(items.front()->row(), 0)->data(Qt::DisplayRole).toULongLong();
}

/// What a window shows of a run: generation rows, first generation row, plotted generations, population
/// rows, the genealogy's figures.
struct Shown {
  int generationRows = 0;
  QString firstGeneration;
  int plotted = 0;
  int populationRows = 0;
  QString genealogy;
};
Shown shown(const MainWindow& w) {
  Shown s;
  s.generationRows = w.generationTable()->rowCount();
  if (s.generationRows > 0) s.firstGeneration = w.generationTable()->table()->item(0, 0)->text();
  s.plotted = w.fitnessPlot()->generationCount();
  s.populationRows = w.populationTable()->table()->rowCount();
  s.genealogy = w.genealogyView()->statsText();
  return s;
}

int distinctColours(const QImage& image) {
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
  return static_cast<int>(colours.size());
}

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { recolab::test::useTestSettings(QStringLiteral("main_window_test")); }

  void runFillsTablesAndCloseStopsCleanly() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("gui-run.db"));
    MainWindow window;
    window.show();
    window.parameterEditor()->setExperiment(tinyExperiment(1000));  // far more than we let it run
    window.controller().setThreads(1);
    window.runPanel()->setDatabaseFile(db);
    QVERIFY(window.runPanel()->startRun());
    QTRY_VERIFY_WITH_TIMEOUT(window.generationTable()->rowCount() >= 2, kRunTimeoutMs);

    QTableWidget* table = window.populationTable()->table();
    QCOMPARE(table->rowCount(), 3);                 // μ robots
    QVERIFY(!table->item(0, 2)->text().isEmpty());  // fitness shown
    table->selectRow(1);
    const quint64 id = table->item(1, 0)->data(Qt::DisplayRole).toULongLong();
    QCOMPARE(window.selectedRobot(), id);

    // Declining keeps the window and the run.
    int asked = 0;
    window.setCloseConfirmation([&] {
      ++asked;
      return false;
    });
    QVERIFY(!window.close());
    QCOMPARE(asked, 1);
    QVERIFY(window.isVisible());
    QVERIFY(window.controller().active());

    // Accepting stops the run cleanly; the window closes once the worker has ended.
    window.setCloseConfirmation([&] {
      ++asked;
      return true;
    });
    QVERIFY(!window.close());  // not yet: the run must end first
    QCOMPARE(asked, 2);
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(!window.isVisible(), 5000);

    const recolab::widgets::RunHistory history = recolab::widgets::readRunHistory(db);
    QCOMPARE(history.status, QStringLiteral("stopped"));
    QVERIFY(history.state.generation >= 1);
    QCOMPARE(static_cast<int>(history.stats.size()), history.state.generation + 1);
    QCOMPARE(history.population.size(), std::size_t{3});

    // Opening the stopped run shows its history and offers to continue it.
    MainWindow viewer;
    viewer.show();
    QVERIFY(viewer.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!viewer.loading(), 10000);
    QCOMPARE(viewer.generationTable()->rowCount(), static_cast<int>(history.stats.size()));
    QCOMPARE(viewer.populationTable()->table()->rowCount(), 3);
    QCOMPARE(viewer.selectedRobot(), static_cast<quint64>(history.population.front().robot.provenance.id));

    // The terms plot of a stored run shows each generation's best robot's terms, read from the database
    // (the distance fitness has one term, "distance", equal to the fitness).
    QCOMPARE(history.bestScores.size(), history.stats.size());
    const QCustomPlot* terms = viewer.fitnessPlot()->termsPlot();
    QCOMPARE(terms->graphCount(), 1);
    QCOMPARE(terms->graph(0)->name(), QStringLiteral("distance"));
    QCOMPARE(terms->graph(0)->dataCount(), static_cast<int>(history.stats.size()));
    const double lastBest = history.stats.back().best;
    QCOMPARE(terms->graph(0)->data()->at(terms->graph(0)->dataCount() - 1)->value, lastBest);
    QCOMPARE(history.bestScores.back().fitness, lastBest);
    QVERIFY(history.physicsNotice.isEmpty());  // computed by this build
    QVERIFY(!viewer.statusBar()->currentMessage().contains(QStringLiteral("physics revision")));

    // The same run marked as computed by the first simulator: opening it warns before anyone resumes it.
    recolab::evolution::RunStore::open(db.toStdString()).setMeta("physics_revision", "1");
    MainWindow old;
    old.show();
    QVERIFY(old.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!old.loading(), 10000);
    QVERIFY2(old.statusBar()->currentMessage().contains(QStringLiteral("computed with physics revision 1")),
             qPrintable(old.statusBar()->currentMessage()));
  }

  void genealogyClickSelectsTheSameRobotInEveryView() {
    // Clicking a node of the genealogy selects that robot — the one clicked — and the population table,
    // the inspector and the 3D replay all show it.
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("lineage.db"));
    runToEnd(tinyExperiment(4), db);
    const recolab::widgets::RunHistory history = recolab::widgets::readRunHistory(db);
    MainWindow window;
    window.show();
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), 10000);
    QVERIFY(window.showView(QStringLiteral("genealogy")));
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    recolab::widgets::GenealogyView* genealogy = window.genealogyView();
    std::set<quint64> population;
    for (const auto& r : history.population) population.insert(r.robot.provenance.id);

    quint64 target = 0;
    for (int round = 0; round < 12; ++round) {
      const auto ids = genealogy->nodeIds();
      QVERIFY(ids.size() > 1);
      target = ids[(static_cast<std::size_t>(round) * 5 + 1) % ids.size()];
      if (target == window.selectedRobot())
        target = ids[(static_cast<std::size_t>(round) * 5 + 2) % ids.size()];
      QTest::mouseClick(genealogy->graphicsView()->viewport(), Qt::LeftButton, {},
                        reveal(*genealogy, target));
      QCOMPARE(window.selectedRobot(), target);
      QCOMPARE(genealogy->selectedRobot(), target);
      QCOMPARE(window.inspector()->robotId(), target);
      // The table highlights the robot if it is in the latest population, and no other row otherwise.
      QCOMPARE(highlightedRow(*window.populationTable()), population.count(target) ? target : quint64{0});
    }
    // The 3D replay shows the robot last clicked.
    QVERIFY(window.showView(QStringLiteral("3d")));
    QTRY_VERIFY_WITH_TIMEOUT(window.replayPanel()->isReady() && !window.replayPanel()->isBusy(),
                             kRunTimeoutMs);
    QCOMPARE(static_cast<quint64>(window.replayPanel()->robot().provenance.id), target);
    QCOMPARE(window.selectedRobot(), target);
  }

  void continueAfterStopKeepsTheWholeHistory() {
    // Stop a run part-way, press "Continue stored run": the plots, tables and genealogy keep every
    // generation from 0, and end up exactly as reopening the database shows them. A finished run offers
    // "Extend to N generations", which continues it without blanking any view.
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("continued.db"));
    MainWindow window;
    window.show();
    window.parameterEditor()->setExperiment(tinyExperiment(30));
    window.controller().setThreads(1);
    window.runPanel()->setDatabaseFile(db);
    auto stopper = connect(&window.controller(), &recolab::widgets::RunController::generationFinished,
                           &window, [&](const recolab::widgets::GenerationSnapshotPtr& s) {
                             if (s->stats.generation >= 1) window.controller().stop();
                           });
    QVERIFY(window.runPanel()->startRun());
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    disconnect(stopper);
    const int stoppedAt = recolab::widgets::readRunHistory(db).state.generation;
    QVERIFY2(stoppedAt >= 1 && stoppedAt < 30, qPrintable(QString::number(stoppedAt)));
    QCOMPARE(window.generationTable()->rowCount(), stoppedAt + 1);

    QPushButton* cont = window.runPanel()->continueButton();
    QVERIFY(cont->isEnabled());
    QCOMPARE(cont->text(), QStringLiteral("Continue stored run"));
    QSignalSpy generations(&window.controller(), &recolab::widgets::RunController::generationFinished);
    QTest::mouseClick(cont, Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(generations.count() >= 1, kRunTimeoutMs);
    // While it runs: the history is still there, the new generation appended to it.
    QCOMPARE(window.generationTable()->table()->item(0, 0)->text(), QStringLiteral("0"));
    QVERIFY(window.generationTable()->rowCount() >= stoppedAt + 2);
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    const Shown continued = shown(window);
    QCOMPARE(continued.generationRows, 31);
    QCOMPARE(continued.firstGeneration, QStringLiteral("0"));
    QCOMPARE(continued.plotted, 31);

    // Reopened, the database shows the same.
    MainWindow viewer;
    viewer.show();
    QVERIFY(viewer.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!viewer.loading(), 10000);
    const Shown reopened = shown(viewer);
    QCOMPARE(continued.generationRows, reopened.generationRows);
    QCOMPARE(continued.firstGeneration, reopened.firstGeneration);
    QCOMPARE(continued.plotted, reopened.plotted);
    QCOMPARE(continued.populationRows, reopened.populationRows);
    QCOMPARE(continued.genealogy, reopened.genealogy);  // founders and f_e from the whole genealogy

    // Finished: "Extend to" 32 generations, in the window that ran it and in the one that opened it.
    for (MainWindow* w : {&window, &viewer}) {
      QPushButton* extend = w->runPanel()->continueButton();
      QCOMPARE(extend->text(), QStringLiteral("Extend to"));
      QVERIFY(!w->runPanel()->extendSpin()->isHidden());
      QVERIFY(extend->isEnabled());
    }
    QCOMPARE(viewer.runPanel()->extendSpin()->value(), 40);  // 10 more by default
    viewer.runPanel()->extendSpin()->setValue(32);
    QSignalSpy more(&viewer.controller(), &recolab::widgets::RunController::runContinued);
    viewer.controller().setThreads(1);
    QTest::mouseClick(viewer.runPanel()->continueButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(more.count() == 1, kRunTimeoutMs);
    // Not blanked: the history is still shown from generation 0 (a new generation may already have landed).
    QVERIFY2(viewer.generationTable()->rowCount() >= 31,
             qPrintable(QString::number(viewer.generationTable()->rowCount())));
    QCOMPARE(viewer.generationTable()->table()->item(0, 0)->text(), QStringLiteral("0"));
    QVERIFY(!viewer.genealogyView()->statsText().isEmpty());
    QTRY_VERIFY_WITH_TIMEOUT(!viewer.controller().active(), kRunTimeoutMs);
    QCOMPARE(viewer.generationTable()->rowCount(), 33);
    QCOMPARE(viewer.fitnessPlot()->generationCount(), 33);
    QCOMPARE(recolab::widgets::readRunHistory(db).state.generation, 32);
  }

  void compareInReplayFromContextMenus() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("compare.db"));
    runToEnd(tinyExperiment(1), db);
    MainWindow window;
    window.resize(1280, 800);
    window.show();
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), 10000);
    recolab::widgets::ReplayPanel* replay = window.replayPanel();
    const quint64 selected = window.selectedRobot();
    QVERIFY(selected != 0);

    // Population table: right click on another robot's row, "Compare robot N in the 3D replay".
    QVERIFY(window.showView(QStringLiteral("population")));
    QTableWidget* table = window.populationTable()->table();
    QVERIFY(table->rowCount() >= 2);
    const int row = table->item(0, 0)->data(Qt::DisplayRole).toULongLong() == selected ? 1 : 0;
    const quint64 other = table->item(row, 0)->data(Qt::DisplayRole).toULongLong();
    const QPoint cell = table->visualItemRect(table->item(row, 0)).center();
    const QStringList menu = chooseFromContextMenu(table->viewport(), cell, QStringLiteral("Compare robot"));
    QVERIFY2(menu.contains(QStringLiteral("Compare robot %1 in the 3D replay").arg(other)),
             qPrintable(menu.join(QLatin1Char('|'))));
    QCOMPARE(window.selectedRobot(), selected);  // comparing does not change the selection
    QVERIFY(window.showView(QStringLiteral("3d")));
    const QStringList both{QStringLiteral("Robot %1").arg(selected), QStringLiteral("Robot %1").arg(other)};
    QTRY_COMPARE_WITH_TIMEOUT(replay->legendEntries(), both, kRunTimeoutMs);
    QCOMPARE(replay->view()->robotCount(), 2);
    // The selected robot's own menu cannot compare it with itself.
    QVERIFY(!window.compareInReplay(selected));
    QVERIFY(!window.compareInReplay(other));  // nor add a robot twice

    // Genealogy: a drawn robot's menu compares it and then removes it again (the selected robot's lineage:
    // its parent at least, which may or may not be the robot compared from the table).
    QVERIFY(window.showView(QStringLiteral("genealogy")));
    QWidget* graph = window.genealogyView()->graphicsView()->viewport();
    const std::vector<quint64> nodes = window.genealogyView()->nodeIds();
    const auto drawn = std::find_if(nodes.begin(), nodes.end(), [&](quint64 id) { return id != selected; });
    QVERIFY2(drawn != nodes.end(), "the genealogy draws no robot besides the selected one");
    const quint64 node = *drawn;
    if (node == other) {
      const QStringList remove =
          chooseFromContextMenu(graph, reveal(*window.genealogyView(), node), QStringLiteral("Remove robot"));
      QVERIFY2(remove.contains(QStringLiteral("Remove robot %1 from the replay comparison").arg(node)),
               qPrintable(remove.join(QLatin1Char('|'))));
      QCOMPARE(replay->comparisonCount(), 0);
      QCOMPARE(replay->legendEntries(), QStringList{both.front()});
      chooseFromContextMenu(graph, reveal(*window.genealogyView(), node), QStringLiteral("Compare robot"));
      QTRY_COMPARE_WITH_TIMEOUT(replay->legendEntries(), both, kRunTimeoutMs);
    } else {
      const QStringList compare = chooseFromContextMenu(graph, reveal(*window.genealogyView(), node),
                                                        QStringLiteral("Compare robot"));
      QVERIFY2(compare.contains(QStringLiteral("Compare robot %1 in the 3D replay").arg(node)),
               qPrintable(compare.join(QLatin1Char('|'))));
      QTRY_COMPARE_WITH_TIMEOUT(replay->legendEntries(),
                                both + QStringList{QStringLiteral("Robot %1").arg(node)}, kRunTimeoutMs);
      const QStringList remove =
          chooseFromContextMenu(graph, reveal(*window.genealogyView(), node), QStringLiteral("Remove robot"));
      QVERIFY2(remove.contains(QStringLiteral("Remove robot %1 from the replay comparison").arg(node)),
               qPrintable(remove.join(QLatin1Char('|'))));
      QCOMPARE(replay->comparisonCount(), 1);
      QCOMPARE(replay->legendEntries(), both);
    }
    // Right-clicking beside the nodes opens no menu.
    QVERIFY(chooseFromContextMenu(graph, QPoint(2, 2), QString()).isEmpty());

    // The population table's menu now offers to remove it.
    QVERIFY(window.showView(QStringLiteral("population")));
    const QStringList again = chooseFromContextMenu(table->viewport(), cell, QStringLiteral("Remove robot"));
    QVERIFY2(again.contains(QStringLiteral("Remove robot %1 from the replay comparison").arg(other)),
             qPrintable(again.join(QLatin1Char('|'))));
    QCOMPARE(replay->comparisonCount(), 0);
  }

  void openingACliRunShowsItsOwnStatus() {
    // The run bar describes the database just opened (made by recolab-cli), not the run shown before it.
    const QString cli =
        QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("../app/recolab-cli"));
    QVERIFY2(QFileInfo::exists(cli), "build the 'recolab-cli' target before running this test");
    QTemporaryDir dir;
    MainWindow window;
    window.show();
    window.parameterEditor()->setExperiment(tinyExperiment(2));
    window.controller().setThreads(1);
    window.runPanel()->setDatabaseFile(dir.filePath(QStringLiteral("gui.db")));
    QVERIFY(window.runPanel()->startRun());
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    QVERIFY2(window.runPanel()->statusText().contains(QStringLiteral("generation 2")),
             qPrintable(window.runPanel()->statusText()));

    const QString experiment = dir.filePath(QStringLiteral("cli.json"));
    recolab::evolution::saveExperiment(experiment.toStdString(), tinyExperiment(1));
    const QString db = dir.filePath(QStringLiteral("cli.db"));
    QProcess process;
    process.start(cli, {QStringLiteral("evolve"), experiment, QStringLiteral("-o"), db,
                        QStringLiteral("--threads"), QStringLiteral("1")});
    QVERIFY(process.waitForFinished(kRunTimeoutMs));
    QVERIFY2(process.exitCode() == 0, process.readAllStandardError().constData());
    QVERIFY(window.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!window.loading(), 10000);
    const QString status = window.runPanel()->statusText();
    QVERIFY2(status.contains(QStringLiteral("finished after generation 1")), qPrintable(status));
    QVERIFY2(!status.contains(QStringLiteral("generation 2")), qPrintable(status));
    QVERIFY(window.runPanel()->etaText().isEmpty());

    // A CLI run killed before it could mark itself stopped (its status still "running") says so.
    recolab::evolution::RunStore::open(db.toStdString()).setMeta("status", "running");
    MainWindow other;
    QVERIFY(other.openFile(db));
    QTRY_VERIFY_WITH_TIMEOUT(!other.loading(), 10000);
    QVERIFY2(other.runPanel()->statusText().contains(QStringLiteral("interrupted")),
             qPrintable(other.runPanel()->statusText()));
  }

  void grabbedViewsHaveContent() {
    MainWindow window;
    window.resize(1280, 800);
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    for (const char* view : {"arena", "parameters", "population"}) {
      QVERIFY(window.showView(QString::fromLatin1(view)));
      QTest::qWait(50);
      const QImage image = window.grab().toImage();
      QVERIFY(!image.isNull());
      QVERIFY2(distinctColours(image) >= kMinColours, view);
    }
    QVERIFY(!window.showView(QStringLiteral("nonsense")));
  }

  void openFileTellsArenasFromExperimentsAndRefusesOtherJson() {
    MainWindow window;
    QStringList errors;
    window.setErrorReporter([&](const QString&, const QString& text) { errors << text; });
    // An arena: the default experiment in that arena, shown in the arena editor.
    QVERIFY(window.openFile(QStringLiteral(RECOLAB_SOURCE_DIR "/arenas/maze.json")));
    QCOMPARE(window.arenaEditor()->arena().name, std::string("maze"));
    QVERIFY(window.parameterEditor()->experiment().has_value());
    QCOMPARE(window.parameterEditor()->experiment()->arena.name, std::string("maze"));
    // An experiment brings its own arena.
    QVERIFY(window.openFile(QStringLiteral(RECOLAB_SOURCE_DIR "/presets/ch4.json")));
    QCOMPARE(window.arenaEditor()->arena().name, std::string("thesis-obstacles"));
    QVERIFY2(errors.isEmpty(), qPrintable(errors.join(QLatin1Char('\n'))));
    // A robot is neither: refused, naming its format.
    QVERIFY(!window.openFile(QStringLiteral(RECOLAB_SOURCE_DIR "/examples/spider.json")));
    QCOMPARE(errors.size(), 1);
    QVERIFY2(errors.front().contains(QLatin1String("recolab-robot")), qPrintable(errors.front()));
  }

  void screenshotCommandWritesPng() {
    // The recolab executable sits next to the tests' build directory (build/app/recolab).
    const QString exe =
        QDir(QCoreApplication::applicationDirPath()).filePath(QStringLiteral("../app/recolab"));
    QVERIFY2(QFileInfo::exists(exe), "build the 'recolab' target before running this test");
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("arena.png"));
    QProcess process;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    if (!env.contains(QStringLiteral("DISPLAY")) && !env.contains(QStringLiteral("QT_QPA_PLATFORM")))
      env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    process.setProcessEnvironment(env);
    process.start(exe,
                  {QStringLiteral("--view"), QStringLiteral("arena"), QStringLiteral("--screenshot"), png});
    QVERIFY(process.waitForFinished(kRunTimeoutMs));
    QVERIFY2(process.exitCode() == 0, process.readAllStandardError().constData());
    const QImage image(png);
    QVERIFY(!image.isNull());
    QVERIFY(image.width() > 100 && image.height() > 100);
    QVERIFY(distinctColours(image) >= kMinColours);

    // A bad view name is a usage error.
    QProcess bad;
    bad.setProcessEnvironment(env);
    bad.start(exe,
              {QStringLiteral("--view"), QStringLiteral("nonsense"), QStringLiteral("--screenshot"), png});
    QVERIFY(bad.waitForFinished(kRunTimeoutMs));
    QCOMPARE(bad.exitCode(), 2);
  }
};

}  // namespace

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
