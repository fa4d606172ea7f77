// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Run controls: start (from the parameter editor's experiment), pause, resume, stop, continue a stored run;
// progress of the current generation and the ETA of the run. Drives a RunController.

#include <QWidget>

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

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
  /// Starts a new run with the edited parameters; false (and a message) if they are invalid.
  bool startRun();
  /// The database a "continue" would resume (set when a run database is opened).
  void setResumableFile(const QString& file);
  QString statusText() const;

  QPushButton* startButton() const { return start_; }
  QPushButton* pauseButton() const { return pause_; }
  QPushButton* resumeButton() const { return resume_; }
  QPushButton* stopButton() const { return stop_; }

 private:
  void updateButtons();
  static QString defaultDatabaseFile(const QString& name);

  RunController& controller_;
  ParameterEditor& parameters_;
  QString resumable_;
  QLineEdit* file_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* pause_ = nullptr;
  QPushButton* resume_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* continue_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* eta_ = nullptr;
};

}  // namespace recolab::widgets
