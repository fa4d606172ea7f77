// SPDX-License-Identifier: GPL-3.0-or-later
// The main window's files: the File and Help menus, recent files, opening an experiment, arena, run
// database or study, saving the experiment, unsaved edits (Save / Discard / Cancel), and closing.
#include <QCloseEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStackedWidget>
#include <QStatusBar>

#include "arena_editor.hpp"
#include "dialogs.hpp"
#include "file_paths.hpp"
#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "run_controller.hpp"
#include "start_screen.hpp"
#include "study_view.hpp"

namespace recolab::widgets {

namespace {

enum class JsonKind { Experiment, Arena, Other };

// What a JSON file holds: an experiment (format recolab-experiment, or experiment sections), an arena (a
// top-level "size", no experiment sections) or something else (e.g. a robot, "format": "recolab-robot").
JsonKind jsonKind(const QString& file, QString* format) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) return JsonKind::Experiment;  // the experiment loader reports it
  const QJsonObject o = QJsonDocument::fromJson(f.readAll()).object();
  *format = o.value(QStringLiteral("format")).toString();
  if (*format == QLatin1String("recolab-experiment")) return JsonKind::Experiment;
  if (!format->isEmpty() && *format != QLatin1String("recolab-arena")) return JsonKind::Other;
  const bool experimentSections = o.contains(QStringLiteral("ea")) || o.contains(QStringLiteral("arena")) ||
                                  o.contains(QStringLiteral("fitness"));
  if (o.contains(QStringLiteral("size")) && !experimentSections) return JsonKind::Arena;
  return experimentSections || o.isEmpty() ? JsonKind::Experiment : JsonKind::Other;
}

}  // namespace

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&New…"), QKeySequence::New, this, [this] {
    if (!maybeSave()) return;
    start_->refresh();
    pages_->setCurrentWidget(start_);
  });
  file->addAction(tr("&Open…"), QKeySequence::Open, this, [this] {
    const QString f =
        QFileDialog::getOpenFileName(this, tr("Open"), {}, tr("Experiments and runs (*.json *.db)"));
    if (!f.isEmpty()) openFile(f);
  });
  file->addAction(tr("Open s&tudy…"), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Open study (a directory written by "
                                                                   "recolab-cli study)"));
    if (!dir.isEmpty()) openStudy(dir);
  });
  file->addAction(tr("&Compare run databases…"), this, [this] {
    const QStringList dbs =
        QFileDialog::getOpenFileNames(this, tr("Compare run databases"), {}, tr("Run databases (*.db)"));
    if (dbs.isEmpty()) return;
    study_->openDatabases(dbs);
    showView(QStringLiteral("study"));
  });
  recentMenu_ = file->addMenu(tr("&Recent"));
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::refreshRecentMenu);
  refreshRecentMenu();
  file->addAction(tr("&Save experiment…"), QKeySequence::Save, this, [this] { saveExperimentAs(); });
  file->addAction(tr("&Export selected robot…"), this, &MainWindow::exportSelected);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&Guide"), QKeySequence::HelpContents, this,
                  [this] { showDocument(QStringLiteral("guide.md")); });
  help->addAction(tr("&File formats"), this, [this] { showDocument(QStringLiteral("formats.md")); });
  help->addSeparator();
  help->addAction(tr("&About ReCoLab"), this,
                  [this] { QMessageBox::about(this, tr("About ReCoLab"), aboutText()); });
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  const QStringList files = StartScreen::recentFiles();
  for (const QString& f : files) {
    const QFileInfo info(f);
    QAction* a = recentMenu_->addAction(QStringLiteral("%1 — %2").arg(info.fileName(), info.absolutePath()),
                                        this, [this, f] { openRecent(f); });
    a->setData(f);
    a->setToolTip(f);
  }
  if (files.isEmpty()) recentMenu_->addAction(tr("(none yet)"))->setEnabled(false);
}

void MainWindow::openRecent(const QString& file) {
  if (!QFileInfo::exists(file)) {
    StartScreen::removeRecentFile(file);
    refreshRecentMenu();
    start_->refresh();
    reportError(tr("Not found"), tr("%1 no longer exists; it was removed from the recent files.").arg(file));
    return;
  }
  openFile(file);
}

bool MainWindow::hasUnsavedChanges() const {
  return parameters_->isModified() || arena_->isModified();
}

void MainWindow::updateModified() {
  setWindowModified(hasUnsavedChanges());
}

bool MainWindow::saveExperimentAs() {
  if (!parameters_->validate()) {
    reportError(tr("Not saved"), tr("The parameters are not valid; see the Parameters tab."));
    return false;
  }
  const QString f = askSaveFileName(this, tr("Save experiment"), experimentFile_, tr("Experiment (*.json)"),
                                    QStringLiteral(".json"));
  if (f.isEmpty()) return false;
  if (!parameters_->saveTo(toPath(f))) {
    reportError(tr("Not saved"), tr("%1 could not be written:\n%2").arg(f, parameters_->generalError()));
    return false;
  }
  statusBar()->showMessage(tr("Saved %1").arg(f));
  return true;
}

bool MainWindow::maybeSave() {
  if (!hasUnsavedChanges()) return true;
  const QString what = parameters_->isModified() && arena_->isModified() ? tr("the parameters and the arena")
                       : arena_->isModified()                            ? tr("the arena")
                                                                         : tr("the parameters");
  const QString name = QString::fromStdString(parameters_->json().value("name", std::string()));
  switch (askSaveChanges(
      this, tr("Unsaved changes"),
      tr("The experiment '%1' has unsaved edits (%2).\nSave the experiment first?").arg(name, what))) {
    case QMessageBox::Save:
      return saveExperimentAs();
    case QMessageBox::Discard:
      return true;
    default:
      return false;  // Cancel (or the box closed): everything stays as it is
  }
}

void MainWindow::newFromPreset(const QString& preset) {
  if (!maybeSave()) return;
  experimentFile_.clear();
  evolution::Experiment e;
  const bool found = parameters_->loadPreset(preset);
  if (!found)
    statusBar()->showMessage(tr("Preset '%1' not found: built-in defaults").arg(preset));
  else
    e = *parameters_->experiment();
  setExperiment(e, {}, found ? preset : QString());
  showWorkbench();
  showView(QStringLiteral("parameters"));
}

bool MainWindow::openFile(const QString& file) {
  if (QFileInfo(file).isDir()) return openStudy(file);
  if (!maybeSave()) return false;  // everything else replaces the experiment shown
  if (file.endsWith(QLatin1String(".db"))) {
    loading_ = true;
    experimentFile_.clear();
    controller_->load(file);
    StartScreen::addRecentFile(file);
    showWorkbench();
    return true;
  }
  QString format;
  const JsonKind kind = jsonKind(file, &format);
  if (kind == JsonKind::Other) {
    reportError(
        tr("Cannot open"),
        format.isEmpty()
            ? tr("%1 is neither an experiment, an arena nor a run database").arg(file)
            : tr("%1 is a '%2' file, not an experiment, an arena or a run database").arg(file, format));
    return false;
  }
  if (kind == JsonKind::Arena) {
    // An arena alone: the default experiment in that arena, shown in the arena editor.
    try {
      const arena::Arena a = arena::loadArena(toPath(file));
      evolution::Experiment e;
      if (parameters_->loadPreset(QStringLiteral("default"))) e = *parameters_->experiment();
      e.arena = a;
      e.arenaFile = QFileInfo(file).absoluteFilePath().toStdString();
      // The preset's goal (A) may not exist in this arena: then aim at the arena's first goal.
      if (!e.goal.empty() && e.goal.find(',') == std::string::npos && !a.findGoal(e.goal) && !a.goals.empty())
        e.goal = a.goals.front().name;
      setExperiment(e, QFileInfo(file).absolutePath());
      experimentFile_.clear();
      StartScreen::addRecentFile(file);
      showWorkbench();
      showView(QStringLiteral("arena"));
      return true;
    } catch (const Error& e) {
      reportError(tr("Cannot open"), QString::fromStdString(e.what()));
      return false;
    }
  }
  try {
    const evolution::Experiment e = evolution::loadExperiment(toPath(file));
    setExperiment(e, QFileInfo(file).absolutePath(), QFileInfo(file).fileName());
    experimentFile_ = QFileInfo(file).absoluteFilePath();
    StartScreen::addRecentFile(file);
    showWorkbench();
    return true;
  } catch (const Error& e) {
    reportError(tr("Cannot open"), QString::fromStdString(e.what()));
    return false;
  }
}

bool MainWindow::openStudy(const QString& dir) {
  if (!study_->openStudy(dir)) {
    reportError(tr("Cannot open study"), study_->errors().join(QLatin1Char('\n')));
    return false;
  }
  showView(QStringLiteral("study"));
  StartScreen::addRecentFile(dir);
  statusBar()->showMessage(tr("Study %1: finished runs from their summaries, runs in progress from their "
                              "databases, re-read every 2 s")
                               .arg(dir));
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  // Unsaved edits first (not again when the window closes itself once a stopped run has ended).
  if (!closeAfterStop_ && !maybeSave()) {
    event->ignore();
    return;
  }
  if (!controller_->active()) {
    event->accept();
    return;
  }
  // During a run: ask, then stop cleanly and close once the worker has ended (the window stays responsive).
  const bool stop = confirmClose_
                        ? confirmClose_()
                        : QMessageBox::question(this, tr("Run in progress"),
                                                tr("A run is in progress. Stop it and close?\nThe run "
                                                   "database keeps every complete generation; the run "
                                                   "can be continued later.")) == QMessageBox::Yes;
  event->ignore();
  if (!stop) return;
  closeAfterStop_ = true;
  statusBar()->showMessage(tr("Stopping the run…"));
  controller_->stop();
}

}  // namespace recolab::widgets
