// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Run controls: start (from the parameter editor's experiment), pause, resume, stop, continue a stored run
// (or, for a finished one, extend it to more generations); progress of the current generation and the ETA
// of the run (paused time excluded). Drives a RunController.

#include <QWidget>
#include <functional>
#include <optional>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace recolab::widgets {

class ParameterEditor;
class RunController;

class RunPanel : public QWidget {
  Q_OBJECT
 public:
  RunPanel(RunController& controller, ParameterEditor& parameters, QWidget* parent = nullptr);

  /// Where the next run's database goes.
  void setDatabaseFile(const QString& file);
  QString databaseFile() const;
  /// Starts a new run with the edited parameters; false (and a message) if they are invalid. An existing
  /// database file asks first: Overwrite, Choose another name (a save dialog) or Cancel.
  bool startRun();
  /// The stored run the Continue button acts on (set when a run database is opened or a run ends): its
  /// file, last complete generation, planned generations and stored status ("finished", "stopped", …; empty
  /// keeps the status line). An unfinished run is continued to its planned generations; a finished one is
  /// offered "extend to N generations" instead. An empty file offers nothing.
  void setStoredRun(const QString& file, int lastGeneration, int plannedGenerations,
                    const QString& status = {});
  /// Another process is writing the stored run (its description, "PID 1234: recolab-cli evolve ...";
  /// empty if it did not record it), or, with nullopt, nobody. While it writes, the status says so and
  /// Continue / Extend are disabled; call setStoredRun() after it to refresh the line.
  void setWriter(const std::optional<QString>& writer);
  bool beingWritten() const { return writer_.has_value(); }
  /// A writer's description for people: "PID 1234 (recolab-cli evolve run.json -o run.db)", the program
  /// without its directory; `brief` (the run bar) keeps only the program and its command: "PID 1234
  /// (recolab-cli evolve …)".
  static QString writerLabel(const QString& writer, bool brief = true);
  QString statusText() const;
  QString etaText() const;

  /// Asked before Continue / Extend replaces the parameters shown with the stored run's: true lets it go on
  /// (the edits saved or discarded). Without one it goes on.
  void setReplaceConfirmation(std::function<bool()> confirm) { confirmReplace_ = std::move(confirm); }

  QPushButton* continueButton() const { return continue_; }
  /// N of "extend to N generations" (shown for a finished run).
  QSpinBox* extendSpin() const { return extendTo_; }

  QPushButton* startButton() const { return start_; }
  QPushButton* pauseButton() const { return pause_; }
  QPushButton* resumeButton() const { return resume_; }
  QPushButton* stopButton() const { return stop_; }

 private:
  void updateButtons();
  /// `file` exists: asks Overwrite / Choose another name / Cancel. False if cancelled; else `file` is the
  /// database to write and `overwrite` whether it may be replaced.
  bool chooseOutput(QString& file, bool& overwrite);
  static QString defaultDatabaseFile(const QString& name);

  std::function<bool()> confirmReplace_;
  RunController& controller_;
  ParameterEditor& parameters_;
  QString resumable_;
  bool finishedRun_ = false;       // the stored run reached its planned generations: offer to extend it
  std::optional<QString> writer_;  // another process writing the stored run (see setWriter)
  QLineEdit* file_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* pause_ = nullptr;
  QPushButton* resume_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* continue_ = nullptr;
  QSpinBox* extendTo_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* eta_ = nullptr;
};

}  // namespace recolab::widgets
