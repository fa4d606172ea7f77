// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Exports the selected robot: ReCoLab JSON, RoboGen JSON, CAD (a directory of STL files for the
/// printed pieces plus the assembly), an Arduino Leonardo sketch directory and a bill of materials, into one
/// output directory, named after the robot (exporter::safeName). The Export button runs on a worker thread
/// (CAD meshing takes seconds); exportSelected() is the same work, synchronous.

#include <QDialog>
#include <QStringList>

#include "recolab/robot/robot.hpp"
#include "recolab/sim/config.hpp"

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace recolab::widgets {

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  ExportDialog(const robot::Robot& robot, QWidget* parent = nullptr);

  /// The servo range and control rate written into the Arduino sketch (default: SimConfig's defaults).
  void setSimConfig(const sim::SimConfig& config);
  void setOutputDirectory(const QString& dir);
  QString outputDirectory() const;
  /// Writes every checked format into the output directory; returns the paths written (files, or the CAD
  /// and Arduino directories). On a failure the message is shown in the dialog and in lastError().
  QStringList exportSelected();
  QString lastError() const { return error_; }
  /// The same as exportSelected() on a worker thread; emits exportFinished on the GUI thread.
  void startExport();
  bool isBusy() const { return busy_; }

 signals:
  void exportFinished(const QStringList& written, const QString& error);

 public:
  /// The format check boxes (for tests and callers that preselect).
  QCheckBox* recolabJsonBox() const { return recolabJson_; }
  QCheckBox* robogenJsonBox() const { return robogenJson_; }
  QCheckBox* cadBox() const { return cad_; }
  QCheckBox* arduinoBox() const { return arduino_; }
  QCheckBox* bomBox() const { return bom_; }
  QCheckBox* sheetBox() const { return sheet_; }
  QCheckBox* firmwareBox() const { return firmware_; }
  /// What the last export said besides the files (fallbacks taken, the sketch's size), one line each.
  QStringList lastNotes() const { return notes_; }

 private:
  /// What to write, captured on the GUI thread so the worker never touches widgets.
  struct Job {
    QString directory;
    bool recolabJson = false, robogenJson = false, cad = false, arduino = false, bom = false, sheet = false;
    bool firmware = false;  ///< build the sketch and measure it (arduino-mk, avr-size)
  };
  Job currentJob() const;
  struct Outcome {
    QStringList written;  ///< paths
    QStringList notes;    ///< warnings and the firmware's size
  };
  /// Does the work; throws on failure.
  static Outcome run(const robot::Robot& robot, const sim::SimConfig& config, const Job& job);
  void report(const Outcome& outcome, const QString& error);

  robot::Robot robot_;
  QLineEdit* directory_ = nullptr;
  QCheckBox* recolabJson_ = nullptr;
  QCheckBox* robogenJson_ = nullptr;
  QCheckBox* cad_ = nullptr;
  QCheckBox* arduino_ = nullptr;
  QCheckBox* bom_ = nullptr;
  QCheckBox* sheet_ = nullptr;
  QCheckBox* firmware_ = nullptr;
  QPushButton* exportButton_ = nullptr;
  sim::SimConfig simConfig_;
  bool busy_ = false;
  QLabel* status_ = nullptr;
  QString error_;
  QStringList notes_;
};

}  // namespace recolab::widgets
