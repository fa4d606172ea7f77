// SPDX-License-Identifier: GPL-3.0-or-later
#include "run_panel.hpp"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QToolButton>

#include "dialogs.hpp"
#include "parameter_editor.hpp"
#include "recolab/common/paths.hpp"
#include "run_controller.hpp"

namespace recolab::widgets {

namespace {

constexpr int kDefaultExtension = 10;  ///< generations "extend to" offers beyond a finished run's last

/// The run bar's line for a stored run, from its database's status.
QString storedRunStatus(const QString& status, int last, int planned) {
  if (last < 0) return QObject::tr("stored run: no generation complete yet");
  if (status == QLatin1String("finished"))
    return QObject::tr("stored run: finished after generation %1").arg(last);
  if (status == QLatin1String("stopped"))
    return QObject::tr("stored run: stopped after generation %1 of %2").arg(last).arg(planned);
  if (status == QLatin1String("failed"))
    return QObject::tr("stored run: failed after generation %1 of %2").arg(last).arg(planned);
  // Its writer never marked it stopped, and no process writes it now (else setWriter says so): killed.
  if (status == QLatin1String("running"))
    return QObject::tr("stored run: interrupted after generation %1 of %2").arg(last).arg(planned);
  return QObject::tr("stored run: generation %1 of %2").arg(last).arg(planned);
}

}  // namespace

QString RunPanel::writerLabel(const QString& writer, bool brief) {
  static const QRegularExpression kDescription(QStringLiteral("^PID (\\d+): (.*)$"));
  const QRegularExpressionMatch m = kDescription.match(writer.trimmed());
  if (!m.hasMatch()) return writer.isEmpty() ? tr("another process (its PID is not recorded yet)") : writer;
  QStringList words = m.captured(2).split(QLatin1Char(' '), Qt::SkipEmptyParts);
  if (words.isEmpty()) return tr("PID %1").arg(m.captured(1));
  words.front() = QFileInfo(words.front()).fileName();
  // The run bar has room for the program and its command ("recolab-cli evolve"); the rest is in tooltips.
  constexpr qsizetype kBriefWords = 2;
  if (brief && words.size() > kBriefWords) {
    words.resize(kBriefWords);
    words << QStringLiteral("…");
  }
  return tr("PID %1 (%2)").arg(m.captured(1), words.join(QLatin1Char(' ')));
}

RunPanel::RunPanel(RunController& controller, ParameterEditor& parameters, QWidget* parent)
    : QWidget(parent), controller_(controller), parameters_(parameters) {
  auto* layout = new QHBoxLayout(this);
  start_ = new QPushButton(tr("▶ Start"));
  pause_ = new QPushButton(tr("❚❚ Pause"));
  pause_->setToolTip(tr("Finishes the evaluations in progress, then waits"));
  resume_ = new QPushButton(tr("Resume"));
  stop_ = new QPushButton(tr("■ Stop"));
  stop_->setToolTip(tr("Stops cleanly: the database keeps every complete generation"));
  continue_ = new QPushButton(tr("Continue stored run"));
  extendTo_ = new QSpinBox;
  extendTo_->setRange(1, 1'000'000);
  extendTo_->setSuffix(tr(" generations"));
  extendTo_->setToolTip(tr("Generation the finished run is extended to"));
  extendTo_->hide();
  file_ = new QLineEdit;
  file_->setPlaceholderText(tr("run database (.db)"));
  auto* browse = new QToolButton;
  browse->setText(QStringLiteral("…"));
  bar_ = new QProgressBar;
  bar_->setMinimumWidth(160);
  status_ = new QLabel(tr("idle"));
  eta_ = new QLabel;
  for (QWidget* w : std::initializer_list<QWidget*>{start_, pause_, resume_, stop_, continue_, extendTo_})
    layout->addWidget(w);
  layout->addWidget(file_, 1);
  layout->addWidget(browse);
  layout->addWidget(bar_);
  layout->addWidget(status_);
  layout->addWidget(eta_);

  connect(browse, &QToolButton::clicked, this, [this] {
    const QString f = askSaveFileName(this, tr("Run database"), file_->text(), tr("Run database (*.db)"),
                                      QStringLiteral(".db"));
    if (!f.isEmpty()) file_->setText(f);
  });
  connect(start_, &QPushButton::clicked, this, [this] { startRun(); });
  connect(pause_, &QPushButton::clicked, &controller_, &RunController::pause);
  connect(resume_, &QPushButton::clicked, &controller_, &RunController::resumeRun);
  connect(stop_, &QPushButton::clicked, &controller_, &RunController::stop);
  connect(continue_, &QPushButton::clicked, this, [this] {
    if (confirmReplace_ && !confirmReplace_()) return;  // the edited parameters stay
    QString error;
    if (!controller_.resume(resumable_, finishedRun_ ? extendTo_->value() : -1, &error))
      status_->setText(tr("cannot continue: %1").arg(error));
  });
  connect(&controller_, &RunController::stateChanged, this, [this](RunController::State s) {
    switch (s) {
      case RunController::State::Running:
        status_->setText(tr("running"));
        break;
      case RunController::State::Paused:
        status_->setText(tr("paused (evaluations in progress finish first)"));
        break;
      case RunController::State::Stopping:
        status_->setText(tr("stopping…"));
        break;
      case RunController::State::Idle:
        break;
    }
    updateButtons();
  });
  connect(&controller_, &RunController::progress, this,
          [this](int generation, int done, int total, double eta) {
            bar_->setRange(0, total);
            bar_->setValue(done);
            bar_->setFormat(tr("gen %1: %v/%m").arg(generation));
            eta_->setText(tr("ETA %1").arg(durationText(eta)));
          });
  connect(&controller_, &RunController::finished, this, [this](int last, const QString& error) {
    status_->setText(error.isEmpty() ? tr("ended after generation %1").arg(last)
                                     : tr("failed: %1").arg(error));
    eta_->clear();
    setStoredRun(controller_.file(), last, controller_.targetGeneration());
  });
  connect(&parameters_, &ParameterEditor::validityChanged, this, [this] { updateButtons(); });
  // What the run costs, on the button that starts it.
  auto showCost = [this] {
    start_->setToolTip(parameters_.costText() +
                       (parameters_.costWarning().isEmpty() ? QString() : "\n" + parameters_.costWarning()));
  };
  connect(&parameters_, &ParameterEditor::costChanged, this, showCost);
  showCost();
  updateButtons();
}

QString RunPanel::defaultDatabaseFile(const QString& name) {
  const QString dir = QString::fromStdString((userDataDirectory() / "runs").string());
  QDir().mkpath(dir);
  return QDir(dir).filePath(
      QStringLiteral("%1-%2.db").arg(name, QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss")));
}

void RunPanel::setDatabaseFile(const QString& file) {
  file_->setText(file);
}
QString RunPanel::databaseFile() const {
  return file_->text();
}

void RunPanel::setStoredRun(const QString& file, int lastGeneration, int plannedGenerations,
                            const QString& status) {
  resumable_ = file;
  finishedRun_ = !file.isEmpty() && lastGeneration >= plannedGenerations;
  if (finishedRun_) {
    continue_->setText(tr("Extend to"));
    continue_->setToolTip(tr("The run is complete: continue it to the number of generations given"));
    extendTo_->setMinimum(lastGeneration + 1);
    extendTo_->setValue(lastGeneration + kDefaultExtension);
  } else {
    continue_->setText(tr("Continue stored run"));
    continue_->setToolTip(tr("Resume the run database from its last complete generation up to generation %1")
                              .arg(plannedGenerations));
  }
  extendTo_->setVisible(finishedRun_);
  if (writer_) {
    continue_->setToolTip(
        tr("Another process is writing this run (%1); it can be continued once that process has ended")
            .arg(writerLabel(*writer_, /*brief=*/false)));
    extendTo_->setToolTip(continue_->toolTip());
  } else {
    extendTo_->setToolTip(tr("Generation the finished run is extended to"));
  }
  if (!file.isEmpty() && !status.isEmpty() && !controller_.active()) {
    // The run bar describes this run now, not the one shown before it.
    if (writer_) {
      status_->setText(
          lastGeneration < 0
              ? tr("being written by %1: no generation complete yet").arg(writerLabel(*writer_))
          : lastGeneration > plannedGenerations  // extended beyond the experiment's count
              ? tr("being written by %1: generation %2").arg(writerLabel(*writer_)).arg(lastGeneration)
              : tr("being written by %1: generation %2 of %3")
                    .arg(writerLabel(*writer_))
                    .arg(lastGeneration)
                    .arg(plannedGenerations));
      status_->setToolTip(writer_->isEmpty() ? status_->text() : *writer_);
    } else {
      status_->setText(storedRunStatus(status, lastGeneration, plannedGenerations));
      status_->setToolTip({});
    }
    eta_->clear();
    // Only if it shows something: a progress bar repaints at once, and a followed run calls this often.
    if (bar_->value() != bar_->minimum() - 1) bar_->reset();
    if (bar_->format() != QLatin1String("%p%")) bar_->setFormat(QStringLiteral("%p%"));
  }
  updateButtons();
}

void RunPanel::setWriter(const std::optional<QString>& writer) {
  writer_ = writer;
  if (!writer_) status_->setToolTip({});  // it named the writer
  updateButtons();
}

QString RunPanel::statusText() const {
  return status_->text();
}

QString RunPanel::etaText() const {
  return eta_->text();
}

bool RunPanel::startRun() {
  if (!parameters_.validate()) {
    status_->setText(tr("fix the parameters first (see the Parameters tab)"));
    return false;
  }
  const evolution::Experiment e = *parameters_.experiment();
  if (file_->text().trimmed().isEmpty()) file_->setText(defaultDatabaseFile(QString::fromStdString(e.name)));
  QString file = file_->text().trimmed();
  bool overwrite = false;
  if (QFileInfo::exists(file) && !chooseOutput(file, overwrite)) {
    status_->setText(tr("not started: %1 exists already").arg(file));
    return false;
  }
  QString error;
  if (!controller_.start(e, file, overwrite, &error)) {
    status_->setText(tr("cannot start: %1").arg(error));
    return false;
  }
  file_->clear();  // the next run gets a fresh default name
  return true;
}

bool RunPanel::chooseOutput(QString& file, bool& overwrite) {
  QMessageBox box(QMessageBox::Question, tr("Run database exists"),
                  tr("%1 exists already.\nOverwrite it (its stored run is lost), or choose another name for "
                     "the new run?")
                      .arg(file),
                  QMessageBox::NoButton, this);
  QPushButton* replace = box.addButton(tr("Overwrite"), QMessageBox::DestructiveRole);
  QPushButton* other = box.addButton(tr("Choose another name…"), QMessageBox::AcceptRole);
  box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(other);
  box.exec();
  if (box.clickedButton() == replace) {
    overwrite = true;
    return true;
  }
  if (box.clickedButton() != other) return false;
  const QString chosen =
      askSaveFileName(this, tr("Run database"), file, tr("Run database (*.db)"), QStringLiteral(".db"));
  if (chosen.isEmpty()) return false;
  file = chosen;
  file_->setText(chosen);
  overwrite = QFileInfo::exists(chosen);  // the file dialog asked before an existing file was chosen
  return true;
}

void RunPanel::updateButtons() {
  const RunController::State s = controller_.state();
  const bool idle = s == RunController::State::Idle;
  start_->setEnabled(idle && parameters_.isValid());
  pause_->setEnabled(s == RunController::State::Running);
  resume_->setEnabled(s == RunController::State::Paused);
  stop_->setEnabled(s == RunController::State::Running || s == RunController::State::Paused);
  continue_->setEnabled(idle && !resumable_.isEmpty() && !writer_);
  extendTo_->setEnabled(idle && !writer_);
}

}  // namespace recolab::widgets
