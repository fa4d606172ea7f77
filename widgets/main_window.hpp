// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The workbench's main window: hosts the views and wires them together (no logic of its own). The run
// controller's snapshots feed the plots and tables; one RobotSelection, shared by every view, says which
// robot the population table, genealogy, inspector and replay show. Unsaved experiment or arena edits are
// marked in the title ([*]) and asked about (Save / Discard / Cancel) before they would be lost: quitting,
// opening another file, a new experiment. File > Recent reopens what was opened or saved; Help shows the
// shipped guide and formats and the About box.

#include <QMainWindow>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "recolab/evolution/experiment.hpp"
#include "recolab/evolution/run_store.hpp"
#include "run_controller.hpp"
#include "stored_run_watcher.hpp"

class QMenu;
class QStackedWidget;
class QTabWidget;

namespace recolab::widgets {

class ArenaEditor;
class FitnessPlot;
class GenealogyView;
class GenerationTable;
class ParameterEditor;
class PopulationTable;
class ReplayPanel;
class RobotInspector;
class RobotSelection;
class RunPanel;
class SignalsPlot;
class StartScreen;
class StudyView;
class StoredRunWatcher;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens an experiment (.json), an arena (.json: the default experiment in that arena), a run database
  /// (.db, loaded on a worker) or a study directory (with study.json: the study view); false if it cannot
  /// be read.
  bool openFile(const QString& file);
  /// Starts a new experiment from a shipped preset (the built-in defaults if it is missing). Both this and
  /// openFile first ask about unsaved edits (false / nothing done if the user cancels).
  void newFromPreset(const QString& preset);
  /// Unsaved experiment or arena edits: asks Save / Discard / Cancel. True if the caller may go on (saved,
  /// discarded, or nothing to save).
  bool maybeSave();
  /// True while the experiment (parameters or arena) has edits not saved.
  bool hasUnsavedChanges() const;
  /// Asks for a file (the .json extension added if missing) and saves the experiment with its arena there.
  bool saveExperimentAs();
  /// File > Recent: the recently opened and saved files and study directories (rebuilt when shown).
  QMenu* recentMenu() const { return recentMenu_; }
  void refreshRecentMenu();
  /// Help > About's text: the version and the physics revision of this build.
  static QString aboutText();
  /// A shipped document ("guide.md", "formats.md"): its installed or source-tree copy, "" if neither.
  static QString documentFile(const QString& name);
  /// Shows a shipped document in a viewer window; false (and a message saying where it is) if missing.
  bool showDocument(const QString& name);
  /// Shows one view: arena | parameters | population | plots | genealogy | 3d | study. False for an unknown
  /// name.
  bool showView(const QString& view);
  /// True while a run database or a study is being read.
  bool loading() const;
  /// Selects a robot everywhere (population table, inspector, genealogy, replay); an unknown id is ignored.
  void selectRobot(quint64 id);
  quint64 selectedRobot() const;
  /// Adds robot `id` to the 3D replay, beside the selected robot (its own colour, named in the legend);
  /// false for an unknown id, the selected robot itself or a robot compared already.
  bool compareInReplay(quint64 id);
  /// The one selection every view reads and writes.
  RobotSelection* selection() const { return selection_; }
  /// What closing during a run asks the user (replaceable for tests and headless use).
  void setCloseConfirmation(std::function<bool()> confirm) { confirmClose_ = std::move(confirm); }
  /// How a file that cannot be opened is reported: a message box unless replaced (headless use, tests).
  void setErrorReporter(std::function<void(const QString& title, const QString& text)> report) {
    reportError_ = std::move(report);
  }

  RunController& controller() { return *controller_; }
  ArenaEditor* arenaEditor() const { return arena_; }
  ParameterEditor* parameterEditor() const { return parameters_; }
  PopulationTable* populationTable() const { return population_; }
  GenerationTable* generationTable() const { return generations_; }
  FitnessPlot* fitnessPlot() const { return fitness_; }
  RunPanel* runPanel() const { return runPanel_; }
  ReplayPanel* replayPanel() const { return replay_; }
  GenealogyView* genealogyView() const { return genealogy_; }
  RobotInspector* inspector() const { return inspector_; }
  StudyView* studyView() const { return study_; }
  /// Follows a run database another process is writing, from when it is opened until that process ends.
  StoredRunWatcher* storedRunWatcher() const { return watcher_; }

 protected:
  void closeEvent(QCloseEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void buildMenus();
  void showWorkbench();
  /// Opens a study directory in the study view.
  bool openStudy(const QString& dir);
  /// `source` names what it came from for the preset box (a preset, a file; empty: custom).
  void setExperiment(const evolution::Experiment& experiment, const QString& baseDir,
                     const QString& source = {});
  void resetRunViews();
  void addGeneration(const GenerationSnapshotPtr& snapshot);
  void showHistory(const RunHistoryPtr& history);
  /// New generations (or the end) of a stored run another process is writing.
  void showLiveUpdate(const StoredRunUpdatePtr& update);
  /// Stops following a stored run being written (another run or file is shown now).
  void stopFollowing();
  /// Fills every run view from a stored run's history; keeps the selected robot if the run holds it (else
  /// selects its best robot). `setEditors`: the parameter and arena editors show its experiment too.
  void fillFromHistory(const RunHistory& history, bool keepSelection, bool setEditors = true);
  void showSelected();
  void replaySelected();
  void exportSelected();
  /// The context menu of a robot in the population table or genealogy: compare it in the replay, or not.
  void showRobotMenu(quint64 id, const QPoint& globalPosition);
  const evolution::StoredRobot* findRobot(quint64 id) const;
  void updateModified();
  void openRecent(const QString& file);

  RunController* controller_ = nullptr;
  RobotSelection* selection_ = nullptr;
  QStackedWidget* pages_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  StartScreen* start_ = nullptr;
  ArenaEditor* arena_ = nullptr;
  ParameterEditor* parameters_ = nullptr;
  PopulationTable* population_ = nullptr;
  GenerationTable* generations_ = nullptr;
  FitnessPlot* fitness_ = nullptr;
  SignalsPlot* signals_ = nullptr;
  GenealogyView* genealogy_ = nullptr;
  RobotInspector* inspector_ = nullptr;
  ReplayPanel* replay_ = nullptr;
  RunPanel* runPanel_ = nullptr;
  StudyView* study_ = nullptr;
  StoredRunWatcher* watcher_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QString experimentFile_;  // where the experiment was opened from or saved to ("" if new)

  evolution::Experiment experiment_;  // of the run shown (for replays and constraints)
  std::vector<evolution::GenerationStats> stats_;
  std::map<std::uint64_t, evolution::StoredRobot> robots_;  // every robot seen (genealogy)
  quint64 inspected_ = 0;                                   // the robot the inspector shows
  quint64 replayed_ = 0;
  bool loading_ = false;
  int followedPlanned_ = 0;  // the generations planned by the run the watcher follows
  bool closeAfterStop_ = false;
  std::function<bool()> confirmClose_;
  std::function<void(const QString&, const QString&)> reportError_;

  void reportError(const QString& title, const QString& text);
};

}  // namespace recolab::widgets
