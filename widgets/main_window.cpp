// SPDX-License-Identifier: GPL-3.0-or-later
// The workbench's main window: building the pages and tabs and wiring the views together, the robot menu,
// the Help documents, and filling the run views from a run (live, stored, or being written by another
// process). The File menu, opening and saving files, unsaved edits and closing are in main_window_files.cpp.
#include "main_window.hpp"

#include <QDialog>
#include <QDialogButtonBox>
#include <QFileInfo>
#include <QGraphicsView>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QScreen>
#include <QSplitter>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <algorithm>

#include "arena_editor.hpp"
#include "export_dialog.hpp"
#include "fitness_plot.hpp"
#include "genealogy_view.hpp"
#include "generation_table.hpp"
#include "parameter_editor.hpp"
#include "population_table.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/sim/simulation.hpp"
#include "replay_panel.hpp"
#include "robot_inspector.hpp"
#include "robot_selection.hpp"
#include "run_panel.hpp"
#include "signals_plot.hpp"
#include "start_screen.hpp"
#include "study_view.hpp"

namespace recolab::widgets {

namespace {

constexpr QSize kPreferredSize{1280, 800};  // px, the initial window size on a large enough screen
constexpr double kMaxScreenFraction = 0.9;  // of the available screen, on smaller ones
constexpr QSize kDocumentSize{900, 700};    // px, the document viewer (Help > Guide)

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("ReCoLab[*]"));
  controller_ = new RunController(this);
  selection_ = new RobotSelection(this);
  start_ = new StartScreen;
  arena_ = new ArenaEditor;
  parameters_ = new ParameterEditor;
  population_ = new PopulationTable;
  generations_ = new GenerationTable;
  fitness_ = new FitnessPlot;
  signals_ = new SignalsPlot;
  genealogy_ = new GenealogyView;
  inspector_ = new RobotInspector;
  replay_ = new ReplayPanel;
  runPanel_ = new RunPanel(*controller_, *parameters_);
  study_ = new StudyView;
  watcher_ = new StoredRunWatcher(this);

  // Pages: the start screen, then the workbench (views in tabs, run controls below).
  tabs_ = new QTabWidget;
  tabs_->addTab(arena_, tr("Arena"));
  tabs_->addTab(parameters_, tr("Parameters"));
  auto* left = new QSplitter(Qt::Vertical);
  left->addWidget(population_);
  left->addWidget(generations_);
  auto* populationPage = new QSplitter;
  populationPage->addWidget(left);
  populationPage->addWidget(inspector_);
  populationPage->setStretchFactor(0, 3);
  populationPage->setStretchFactor(1, 2);
  tabs_->addTab(populationPage, tr("Population"));
  auto* plots = new QSplitter(Qt::Vertical);
  plots->addWidget(fitness_);
  plots->addWidget(signals_);
  tabs_->addTab(plots, tr("Plots"));
  tabs_->addTab(genealogy_, tr("Genealogy"));
  tabs_->addTab(replay_, tr("3D replay"));
  tabs_->addTab(study_, tr("Study"));
  auto* workbench = new QWidget;
  auto* layout = new QVBoxLayout(workbench);
  layout->addWidget(tabs_, 1);
  layout->addWidget(runPanel_);
  pages_ = new QStackedWidget;
  pages_->addWidget(start_);
  pages_->addWidget(workbench);
  setCentralWidget(pages_);
  buildMenus();
  // Never larger than the screen: at most 90 % of the available area, else the preferred size.
  const QRect available = screen() ? screen()->availableGeometry() : QRect(QPoint(), kPreferredSize);
  resize(std::min(kPreferredSize.width(), static_cast<int>(available.width() * kMaxScreenFraction)),
         std::min(kPreferredSize.height(), static_cast<int>(available.height() * kMaxScreenFraction)));

  // Unsaved edits: the experiment's form (with its arena) and the arena editor's own history.
  connect(parameters_, &ParameterEditor::modifiedChanged, this, &MainWindow::updateModified);
  // The editor's own preset box, and Continue / Extend of a stored run, replace the form: unsaved edits are
  // asked about first, as quitting and opening do.
  parameters_->setReplaceConfirmation([this] { return maybeSave(); });
  runPanel_->setReplaceConfirmation([this] { return maybeSave(); });
  connect(parameters_, &ParameterEditor::presetLoaded, this, [this](const QString& name) {
    experimentFile_.clear();
    setExperiment(*parameters_->experiment(), {}, name);  // the arena editor shows the preset's arena too
  });
  connect(arena_, &ArenaEditor::modifiedChanged, this, &MainWindow::updateModified);
  connect(parameters_, &ParameterEditor::saved, this, [this](const QString& file) {
    experimentFile_ = file;
    arena_->markSaved();  // the experiment holds its arena
    StartScreen::addRecentFile(file);
  });
  connect(arena_, &ArenaEditor::fileSaved, this,
          [](const QString& file) { StartScreen::addRecentFile(file); });

  // Editing: the arena belongs to the experiment; replays use it too.
  connect(arena_, &ArenaEditor::arenaChanged, parameters_, &ParameterEditor::setArena);
  connect(arena_, &ArenaEditor::arenaChanged, replay_, &ReplayPanel::setArena);
  connect(start_, &StartScreen::newFromPreset, this, &MainWindow::newFromPreset);
  connect(start_, &StartScreen::openRequested, this, &MainWindow::openFile);

  // The run: snapshots into the plots and tables.
  connect(controller_, &RunController::runStarted, this,
          [this](const QString& file, const evolution::Experiment& e) {
            stopFollowing();
            resetRunViews();
            replay_->clearComparisons();  // another run: its robots are not comparable with these
            experiment_ = e;
            StartScreen::addRecentFile(file);
            statusBar()->showMessage(tr("Running %1").arg(file));
          });
  connect(controller_, &RunController::runContinued, this, [this](const RunHistoryPtr& h) {
    // A continued run: its whole history stays in the views, the new generations are appended to it.
    stopFollowing();
    fillFromHistory(*h, /*keepSelection=*/true);
    StartScreen::addRecentFile(h->file);
    statusBar()->showMessage(tr("Continuing %1 after generation %2").arg(h->file).arg(h->state.generation));
  });
  connect(controller_, &RunController::generationFinished, this, &MainWindow::addGeneration);
  connect(controller_, &RunController::finished, this, [this](int last, const QString& error) {
    statusBar()->showMessage(error.isEmpty() ? tr("Run ended after generation %1").arg(last) : error);
    if (closeAfterStop_) close();
  });
  connect(controller_, &RunController::historyLoaded, this, &MainWindow::showHistory);
  connect(watcher_, &StoredRunWatcher::updated, this, &MainWindow::showLiveUpdate);
  connect(controller_, &RunController::loadFailed, this, [this](const QString& file, const QString& error) {
    loading_ = false;
    reportError(tr("Cannot open run"), tr("%1:\n%2").arg(file, error));
  });

  // Selection: one state; any view can pick the robot the others show.
  population_->setSelection(selection_);
  genealogy_->setSelection(selection_);
  connect(selection_, &RobotSelection::changed, this, &MainWindow::showSelected);
  connect(tabs_, &QTabWidget::currentChanged, this, [this] { replaySelected(); });
  connect(replay_, &ReplayPanel::replayReady, this, [this] { signals_->setRecording(replay_->recording()); });

  // Comparison: a robot's context menu in the population table or the genealogy adds it to the replay.
  QTableWidget* table = population_->table();
  table->setContextMenuPolicy(Qt::CustomContextMenu);
  table->viewport()->installEventFilter(this);  // a right click must not select the robot it points at
  connect(table, &QWidget::customContextMenuRequested, this, [this, table](const QPoint& pos) {
    const QTableWidgetItem* item = table->itemAt(pos);
    if (!item) return;
    const quint64 id = table->item(item->row(), 0)->data(Qt::DisplayRole).toULongLong();
    showRobotMenu(id, table->viewport()->mapToGlobal(pos));
  });
  QGraphicsView* graph = genealogy_->graphicsView();
  graph->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(graph, &QWidget::customContextMenuRequested, this, [this, graph](const QPoint& pos) {
    constexpr int kHitPixels = 12;  // about a node's radius on the screen
    for (const quint64 id : genealogy_->nodeIds())
      if ((genealogy_->nodeViewportPosition(id) - pos).manhattanLength() <= kHitPixels) {
        showRobotMenu(id, graph->viewport()->mapToGlobal(pos));
        return;
      }
  });
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  // The population table selects a row on any button press; the right button opens the robot's menu
  // instead (the context menu event still follows), so comparing a robot keeps the one selected.
  if (watched == population_->table()->viewport() &&
      (event->type() == QEvent::MouseButtonPress || event->type() == QEvent::MouseButtonDblClick) &&
      static_cast<QMouseEvent*>(event)->button() == Qt::RightButton)
    return true;
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::showRobotMenu(quint64 id, const QPoint& globalPosition) {
  if (!findRobot(id)) return;
  QMenu menu(this);
  const std::vector<std::uint64_t> compared = replay_->comparedRobots();
  if (std::find(compared.begin(), compared.end(), id) != compared.end()) {
    menu.addAction(tr("Remove robot %1 from the replay comparison").arg(id), this,
                   [this, id] { replay_->removeComparisonRobot(id); });
  } else {
    QAction* compare = menu.addAction(tr("Compare robot %1 in the 3D replay").arg(id), this,
                                      [this, id] { compareInReplay(id); });
    compare->setEnabled(id != selection_->robot());
  }
  menu.addAction(tr("Show robot %1 in the 3D replay").arg(id), this, [this, id] {
    selectRobot(id);
    showView(QStringLiteral("3d"));
  });
  menu.exec(globalPosition);
}

bool MainWindow::compareInReplay(quint64 id) {
  const evolution::StoredRobot* r = findRobot(id);
  if (!r || id == selection_->robot() || !replay_->addComparison(experiment_, r->robot, experiment_.seed))
    return false;
  statusBar()->showMessage(
      tr("Robot %1 is replayed beside robot %2 in the 3D replay tab; remove it with the × "
         "beside its name in the legend")
          .arg(id)
          .arg(selection_->robot()));
  return true;
}

MainWindow::~MainWindow() = default;

QString MainWindow::aboutText() {
  return tr("<h3>ReCoLab %1</h3>"
            "<p>A workbench for co-evolving the bodies and brains of modular robots, with optional lifetime "
            "learning (ReCoAl).</p>"
            "<p>Physics revision %2: runs computed with another revision are flagged when opened.</p>"
            "<p>Built with Qt %3 (running on Qt %4). Licence: GPL-3.0-or-later.</p>")
      .arg(QString::fromLatin1(recolab::version()))
      .arg(sim::kPhysicsRevision)
      .arg(QStringLiteral(QT_VERSION_STR), QString::fromLatin1(qVersion()));
}

QString MainWindow::documentFile(const QString& name) {
  // The installed share directory, else the source tree (recolab::dataDirectories lists both).
  try {
    return QString::fromStdString(dataFile("docs/" + name.toStdString()).string());
  } catch (const Error&) {
    return {};
  }
}

bool MainWindow::showDocument(const QString& name) {
  const QString file = documentFile(name);
  if (file.isEmpty()) {
    QStringList searched;
    for (const auto& d : dataDirectories()) searched << QString::fromStdString((d / "docs").string());
    reportError(tr("Document not installed"),
                tr("docs/%1 is not installed with this build, and no source tree was found.\nLooked in:\n%2\n"
                   "It is in the docs/ directory of the ReCoLab source distribution.")
                    .arg(name, searched.join(QLatin1Char('\n'))));
    return false;
  }
  auto* dialog = new QDialog(this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->setObjectName(QStringLiteral("documentViewer"));
  dialog->setWindowTitle(tr("ReCoLab — %1").arg(name));
  auto* browser = new QTextBrowser(dialog);
  browser->setOpenExternalLinks(true);
  browser->setSearchPaths({QFileInfo(file).absolutePath()});
  browser->setSource(QUrl::fromLocalFile(file), QTextDocument::MarkdownResource);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
  connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
  auto* layout = new QVBoxLayout(dialog);
  layout->addWidget(browser, 1);
  layout->addWidget(buttons);
  const QRect available = screen() ? screen()->availableGeometry() : QRect(QPoint(), kDocumentSize);
  dialog->resize(std::min(kDocumentSize.width(), static_cast<int>(available.width() * kMaxScreenFraction)),
                 std::min(kDocumentSize.height(), static_cast<int>(available.height() * kMaxScreenFraction)));
  dialog->show();
  return true;
}

void MainWindow::showWorkbench() {
  pages_->setCurrentIndex(1);
}

bool MainWindow::loading() const {
  return loading_ || study_->loading();
}

void MainWindow::reportError(const QString& title, const QString& text) {
  if (reportError_)
    reportError_(title, text);
  else
    QMessageBox::warning(this, title, text);
}

void MainWindow::setExperiment(const evolution::Experiment& experiment, const QString& baseDir,
                               const QString& source) {
  experiment_ = experiment;
  parameters_->setExperiment(experiment, baseDir.toStdString(), source);
  arena_->setArena(experiment.arena);
  parameters_->markSaved();  // the arena editor handed the same arena back: nothing edited yet
  setWindowTitle(tr("ReCoLab — %1[*]").arg(QString::fromStdString(experiment.name)));
  updateModified();
}

void MainWindow::resetRunViews() {
  stats_.clear();
  robots_.clear();
  selection_->clear();
  inspected_ = replayed_ = 0;
  inspector_->clear();
  population_->clear();
  generations_->clear();
  fitness_->clear();
  genealogy_->setRobots({});
}

void MainWindow::addGeneration(const GenerationSnapshotPtr& snapshot) {
  stats_.push_back(snapshot->stats);
  for (const auto& r : snapshot->newRobots) robots_[r.robot.provenance.id] = r;
  fitness_->appendGeneration(snapshot->stats, snapshot->population.empty()
                                                  ? fitness::Score{}
                                                  : snapshot->population.front().result.score);
  generations_->appendGeneration(snapshot->stats);
  population_->setPopulation(snapshot->stats.generation, snapshot->population);
  std::vector<evolution::StoredRobot> all;
  all.reserve(robots_.size());
  for (const auto& [id, r] : robots_) all.push_back(r);
  genealogy_->setRobots(all);
  std::vector<std::uint64_t> ids;
  for (const auto& r : snapshot->population) ids.push_back(r.robot.provenance.id);
  genealogy_->setStats(stats_, ids);
}

void MainWindow::fillFromHistory(const RunHistory& h, bool keepSelection, bool setEditors) {
  const quint64 kept = keepSelection ? selection_->robot() : 0;
  const quint64 replayed = replayed_;
  if (setEditors)
    setExperiment(h.experiment, QFileInfo(h.file).absolutePath(), QFileInfo(h.file).fileName());
  else
    experiment_ = h.experiment;
  resetRunViews();
  stats_ = h.stats;
  for (const auto& r : h.robots) robots_[r.robot.provenance.id] = r;
  fitness_->setHistory(stats_, h.bestScores);
  generations_->setHistory(stats_);
  population_->setPopulation(h.state.generation, h.population);
  genealogy_->setRobots(h.robots);
  std::vector<std::uint64_t> ids;
  for (const auto& r : h.population) ids.push_back(r.robot.provenance.id);
  genealogy_->setStats(stats_, ids);
  if (kept != 0 && findRobot(kept)) {
    replayed_ = replayed == kept ? kept : 0;  // the same robot in the same run: no new replay
    selectRobot(kept);
  } else if (!h.population.empty()) {
    selectRobot(h.population.front().robot.provenance.id);
  }
}

void MainWindow::showHistory(const RunHistoryPtr& h) {
  replay_->clearComparisons();  // another run: its robots are not comparable with these
  fillFromHistory(*h, /*keepSelection=*/false);
  const bool complete = h->state.generation >= h->experiment.ea.generations;
  const QString status = h->status.isEmpty() ? QStringLiteral("unknown") : h->status;
  if (h->beingWritten) {
    // Another process is writing it: follow it until that process ends.
    followedPlanned_ = h->experiment.ea.generations;
    watcher_->watch(h->file, h->state);
    runPanel_->setWriter(h->writer);
    runPanel_->setStoredRun(h->file, h->state.generation, h->experiment.ea.generations, status);
    statusBar()->showMessage(tr("%1 is being written by %2: generations 0–%3 so far; the views follow it")
                                 .arg(h->file, RunPanel::writerLabel(h->writer, /*brief=*/false))
                                 .arg(h->state.generation));
  } else {
    stopFollowing();  // the run shown before, if it was followed
    runPanel_->setWriter(std::nullopt);
    runPanel_->setStoredRun(h->file, h->state.generation, h->experiment.ea.generations, status);
    statusBar()->showMessage(tr("%1: generations 0–%2, status %3%4")
                                 .arg(h->file)
                                 .arg(h->state.generation)
                                 .arg(h->status.isEmpty() ? tr("unknown") : h->status)
                                 .arg(complete ? tr(" — \"Extend to\" continues it to more generations")
                                               : tr(" — \"Continue stored run\" resumes it")));
  }
  if (!h->physicsNotice.isEmpty()) {
    // Another simulator computed this run: say so where the user looks before resuming or replaying.
    statusBar()->showMessage(tr("Warning: %1").arg(h->physicsNotice));
    statusBar()->setToolTip(h->physicsNotice);
  } else if (!h->physicsNote.isEmpty()) {
    // An earlier revision that this build still computes exactly: say which physics it runs on.
    statusBar()->setToolTip(h->physicsNote);
  }
  loading_ = false;
}

void MainWindow::showLiveUpdate(const StoredRunUpdatePtr& u) {
  if (controller_->active()) return;  // the workbench's own run owns the views now
  if (u->reload)
    fillFromHistory(*u->reload, /*keepSelection=*/true, /*setEditors=*/false);
  else
    for (const auto& g : u->generations) addGeneration(g);
  const int planned = followedPlanned_;
  if (u->writing) {
    runPanel_->setWriter(u->writer);
    runPanel_->setStoredRun(u->file, u->lastGeneration, planned,
                            u->status.isEmpty() ? QStringLiteral("unknown") : u->status);
    statusBar()->showMessage(
        u->error.isEmpty() ? tr("%1 is being written by %2: generations 0–%3 so far; the views follow it")
                                 .arg(u->file, RunPanel::writerLabel(u->writer, /*brief=*/false))
                                 .arg(u->lastGeneration)
                           : tr("%1: %2 (tried again in a moment)").arg(u->file, u->error));
    return;
  }
  // The writer has ended: this was the final read; the run is a stored run like any other now.
  runPanel_->setWriter(std::nullopt);
  runPanel_->setStoredRun(u->file, u->lastGeneration, planned,
                          u->status.isEmpty() ? QStringLiteral("unknown") : u->status);
  statusBar()->showMessage(
      u->error.isEmpty() ? tr("%1: its writer has ended; generations 0–%2, status %3")
                               .arg(u->file)
                               .arg(u->lastGeneration)
                               .arg(u->status)
                         : tr("%1: its writer has ended, but it cannot be read: %2").arg(u->file, u->error));
}

void MainWindow::stopFollowing() {
  if (!watcher_->watching()) return;
  watcher_->stop();
  runPanel_->setWriter(std::nullopt);
}

const evolution::StoredRobot* MainWindow::findRobot(quint64 id) const {
  const auto it = robots_.find(id);
  return it == robots_.end() ? population_->robot(id) : &it->second;
}

void MainWindow::selectRobot(quint64 id) {
  if (findRobot(id)) selection_->select(id);  // the views follow selection_
}

quint64 MainWindow::selectedRobot() const {
  return selection_->robot();
}

void MainWindow::showSelected() {
  // The population table and genealogy follow the selection themselves; the inspector and replay from here.
  const quint64 id = selection_->robot();
  const evolution::StoredRobot* r = findRobot(id);
  if (!r) {
    inspector_->clear();
    inspected_ = 0;
    return;
  }
  if (inspected_ != id) inspector_->setRobot(r->robot, experiment_.body.constraints);
  inspected_ = id;
  replaySelected();
}

void MainWindow::replaySelected() {
  // Replays cost a simulation: only when a view that shows them is open, and once per robot.
  const QWidget* current = tabs_->currentWidget();
  const bool shown = current == replay_ || current == signals_->parentWidget();
  const quint64 selected = selection_->robot();
  const evolution::StoredRobot* r = findRobot(selected);
  if (!shown || !r || replayed_ == selected) return;
  replayed_ = selected;
  replay_->setArena(experiment_.arena);
  replay_->replay(experiment_, r->robot, experiment_.seed);
}

void MainWindow::exportSelected() {
  const evolution::StoredRobot* r = findRobot(selection_->robot());
  if (!r) {
    QMessageBox::information(this, tr("Export"), tr("Select a robot in the population table first."));
    return;
  }
  ExportDialog dialog(r->robot, this);
  dialog.exec();
}

bool MainWindow::showView(const QString& view) {
  static const std::map<QString, int> kTabs{
      {QStringLiteral("arena"), 0}, {QStringLiteral("parameters"), 1}, {QStringLiteral("population"), 2},
      {QStringLiteral("plots"), 3}, {QStringLiteral("genealogy"), 4},  {QStringLiteral("3d"), 5},
      {QStringLiteral("study"), 6}};
  const auto it = kTabs.find(view);
  if (it == kTabs.end()) return false;
  showWorkbench();
  tabs_->setCurrentIndex(it->second);
  return true;
}

}  // namespace recolab::widgets
