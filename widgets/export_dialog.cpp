// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_dialog.hpp"

#include <QCheckBox>
#include <QCoreApplication>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QPushButton>
#include <QThreadPool>
#include <QVBoxLayout>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include "file_paths.hpp"
#include "recolab/export/export.hpp"

namespace recolab::widgets {

ExportDialog::ExportDialog(const robot::Robot& robot, QWidget* parent) : QDialog(parent), robot_(robot) {
  setWindowTitle(tr("Export %1").arg(QString::fromStdString(robot.name)));
  directory_ = new QLineEdit(QDir::currentPath(), this);
  auto* browse = new QPushButton(tr("Browse…"), this);
  recolabJson_ = new QCheckBox(tr("ReCoLab robot JSON (<name>.robot.json)"), this);
  robogenJson_ = new QCheckBox(tr("RoboGen robot JSON (<name>.robogen.json)"), this);
  cad_ = new QCheckBox(tr("CAD: STL of every printed piece + assembly STL/OBJ (<name>-cad/)"), this);
  arduino_ = new QCheckBox(tr("Arduino Leonardo sketch (<name>/<name>.ino + Makefile)"), this);
  bom_ = new QCheckBox(tr("Bill of materials (<name>-bom.csv, .md)"), this);
  sheet_ = new QCheckBox(
      tr("Assembly sheet: parts to print, components, steps with pictures, wiring (<name>-sheet/index.html)"),
      this);
  for (QCheckBox* box : {recolabJson_, robogenJson_, cad_, arduino_, bom_, sheet_}) box->setChecked(true);
  firmware_ = new QCheckBox(tr("Build the sketch and report its flash and RAM (Debian's arduino-mk; about a "
                               "minute)"),
                            this);
  firmware_->setToolTip(tr("Needs the packages arduino-core-avr, arduino-mk, gcc-avr and avr-libc"));
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* buttons = new QDialogButtonBox(this);
  exportButton_ = buttons->addButton(tr("Export"), QDialogButtonBox::ActionRole);
  buttons->addButton(QDialogButtonBox::Close);

  auto* dirRow = new QHBoxLayout;
  dirRow->addWidget(directory_, 1);
  dirRow->addWidget(browse);
  auto* form = new QFormLayout;
  form->addRow(tr("Directory:"), dirRow);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  for (QCheckBox* box : {recolabJson_, robogenJson_, cad_, arduino_, bom_, sheet_, firmware_})
    layout->addWidget(box);
  layout->addWidget(status_);
  layout->addWidget(buttons);

  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export directory"), directory_->text());
    if (!dir.isEmpty()) directory_->setText(dir);
  });
  // Export keeps the dialog open so that the result can be read; Close dismisses it.
  connect(exportButton_, &QPushButton::clicked, this, &ExportDialog::startExport);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

void ExportDialog::setSimConfig(const sim::SimConfig& config) {
  simConfig_ = config;
}
void ExportDialog::setOutputDirectory(const QString& dir) {
  directory_->setText(dir);
}
QString ExportDialog::outputDirectory() const {
  return directory_->text();
}

ExportDialog::Job ExportDialog::currentJob() const {
  Job job;
  job.directory = directory_->text();
  job.recolabJson = recolabJson_->isChecked();
  job.robogenJson = robogenJson_->isChecked();
  job.cad = cad_->isChecked();
  job.arduino = arduino_->isChecked();
  job.bom = bom_->isChecked();
  job.sheet = sheet_->isChecked();
  job.firmware = firmware_->isChecked() && (job.arduino || job.sheet);
  return job;
}

ExportDialog::Outcome ExportDialog::run(const robot::Robot& robot, const sim::SimConfig& config,
                                        const Job& job) {
  if (!job.recolabJson && !job.robogenJson && !job.cad && !job.arduino && !job.bom && !job.sheet)
    throw std::runtime_error("no format selected");
  const QDir dir(job.directory);
  if (job.directory.isEmpty() || !QDir().mkpath(dir.absolutePath()))
    throw std::runtime_error("cannot create directory '" + job.directory.toStdString() + "'");
  // One name for every output: the robot's name made file-safe, with its id within a run.
  std::string name = robot.name;
  if (robot.provenance.id != 0) name += "-" + std::to_string(robot.provenance.id);
  name = exporter::safeName(name);
  const QString base = dir.absoluteFilePath(QString::fromStdString(name));
  Outcome outcome;
  QStringList& written = outcome.written;
  if (job.recolabJson) {
    robot::saveRobot(toPath(base + QStringLiteral(".robot.json")), robot);
    written << base + QStringLiteral(".robot.json");
  }
  if (job.robogenJson) {
    robot::saveRobogenRobot(toPath(base + QStringLiteral(".robogen.json")), robot);
    written << base + QStringLiteral(".robogen.json");
  }
  if (job.cad || job.arduino || job.bom || job.sheet) {
    exporter::ExportOptions options;
    options.name = name;
    if (job.cad) options.stlDir = toPath(base + QStringLiteral("-cad"));
    if (job.arduino) options.arduinoDir = toPath(base);
    if (job.bom) options.bomFile = toPath(base + QStringLiteral("-bom"));
    if (job.sheet) options.sheetDir = toPath(base + QStringLiteral("-sheet"));
    options.measureFirmware = job.firmware;
    options.arduino.actuationHz = config.actuationHz;
    options.arduino.servoRangeDeg = config.servo.rangeDeg;
    const exporter::ExportResult result = exporter::exportRobot(robot, options);
    for (const auto& f : result.files) written << fromPath(f);
    for (const auto& w : result.warnings) outcome.notes << QString::fromStdString(w);
    if (job.firmware)
      outcome.notes << tr("Firmware: %1").arg(QString::fromStdString(result.firmware.describe()));
  }
  return outcome;
}

QStringList ExportDialog::exportSelected() {
  Outcome outcome;
  QString error;
  try {
    outcome = run(robot_, simConfig_, currentJob());
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  report(outcome, error);
  return outcome.written;
}

void ExportDialog::startExport() {
  if (busy_) return;
  busy_ = true;
  exportButton_->setEnabled(false);
  status_->setText(tr("Exporting…"));
  QPointer<ExportDialog> self(this);
  QThreadPool::globalInstance()->start([self, robot = robot_, config = simConfig_, job = currentJob()] {
    Outcome outcome;
    QString error;
    try {
      outcome = run(robot, config, job);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        QCoreApplication::instance(),
        [self, outcome, error] {
          if (!self) return;
          self->busy_ = false;
          self->exportButton_->setEnabled(true);
          self->report(outcome, error);
        },
        Qt::QueuedConnection);
  });
}

void ExportDialog::report(const Outcome& outcome, const QString& error) {
  error_ = error;
  notes_ = outcome.notes;
  const QStringList& written = outcome.written;
  QString text = error.isEmpty()
                     ? tr("Wrote %1 files:\n%2").arg(written.size()).arg(written.join(QLatin1Char('\n')))
                     : tr("Export failed: %1").arg(error);
  if (!notes_.isEmpty()) text += QStringLiteral("\n\n") + notes_.join(QLatin1Char('\n'));
  status_->setText(text);
  emit exportFinished(written, error);
}

}  // namespace recolab::widgets
