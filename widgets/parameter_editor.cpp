// SPDX-License-Identifier: GPL-3.0-or-later
// The parameter editor: its layout (preset box, cost estimate, tabs, banner), the experiment shown and its
// presets, unsaved edits, validation (the core's experimentProblems), the run's cost estimate and saving.
// The form's fields (built from the parameter table, read back, marked with their problems) are in
// parameter_editor_fields.cpp.
#include "parameter_editor.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTabWidget>
#include <QThread>
#include <QVBoxLayout>
#include <algorithm>

#include "dialogs.hpp"
#include "simulation_speed.hpp"

namespace recolab::widgets {

namespace {

constexpr double kHours = 3600.0;  // s: from here on the estimate warns
const char* const kModifiedMark = " (modified)";

}  // namespace

ParameterEditor::ParameterEditor(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Preset:")));
  presets_ = new QComboBox;
  presets_->setObjectName(QStringLiteral("presetBox"));
  presets_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  presets_->setToolTip(
      tr("What the form holds: a shipped preset, the file opened, or custom; choosing a "
         "preset loads it"));
  for (const std::string& name : evolution::presetNames())
    presets_->addItem(QString::fromStdString(name), QString::fromStdString(name));
  connect(presets_, &QComboBox::activated, this, [this](int index) {
    const QString name = presets_->itemData(index).toString();
    if (name.isEmpty() || (sourceIsPreset_ && name == source_ && !modified_)) return refreshPresetBox();
    choosePreset(name);
  });
  top->addWidget(presets_);
  load_ = new QPushButton(tr("Load preset"));
  load_->setToolTip(tr("Loads the preset chosen in the box again, replacing the form"));
  connect(load_, &QPushButton::clicked, this, [this] {
    const QString name = presets_->currentData().toString();
    if (!name.isEmpty()) choosePreset(name);
  });
  top->addWidget(load_);
  top->addStretch();
  auto* save = new QPushButton(tr("Save experiment…"));
  connect(save, &QPushButton::clicked, this, [this] {
    const QString f =
        askSaveFileName(this, tr("Save experiment"), {}, tr("Experiment (*.json)"), QStringLiteral(".json"));
    if (!f.isEmpty()) saveTo(f.toStdString());
  });
  connect(this, &ParameterEditor::validityChanged, save, &QPushButton::setEnabled);
  top->addWidget(save);
  layout->addLayout(top);
  // The cost and its warning keep their room whatever they say, and the problems are listed below the
  // fields: an edit never moves the fields under the mouse.
  const int line = fontMetrics().lineSpacing();
  cost_ = new QLabel;
  cost_->setObjectName(QStringLiteral("costEstimate"));
  cost_->setWordWrap(true);
  cost_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  cost_->setMinimumHeight(3 * line);  // the longest (with learning) takes 2 lines at 1200 px, 3 at 800
  layout->addWidget(cost_);
  costWarning_ = new QLabel;
  costWarning_->setObjectName(QStringLiteral("costWarning"));
  costWarning_->setWordWrap(true);
  costWarning_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  costWarning_->setStyleSheet(QStringLiteral("color: #b45a00; font-weight: bold"));
  costWarning_->setMinimumHeight(line);
  QSizePolicy keep = costWarning_->sizePolicy();
  keep.setRetainSizeWhenHidden(true);
  costWarning_->setSizePolicy(keep);
  costWarning_->hide();
  layout->addWidget(costWarning_);
  banner_ = new QLabel;
  banner_->setWordWrap(true);
  banner_->setStyleSheet(QStringLiteral("color: #c82828; font-weight: bold"));
  banner_->hide();
  tabs_ = new QTabWidget;
  layout->addWidget(tabs_, 1);
  layout->addWidget(banner_);
  connect(&SimulationSpeed::instance(), &SimulationSpeed::measured, this, [this](const QString& key, double) {
    if (key == costKey_) updateCost(costed_);
  });
  setExperiment(evolution::Experiment{});
}

void ParameterEditor::setExperiment(const evolution::Experiment& experiment,
                                    const std::filesystem::path& baseDir, const QString& source) {
  base_ = evolution::toJson(experiment);
  baseDir_ = baseDir;
  source_ = source;
  sourceIsPreset_ = !source.isEmpty() && presets_->findData(source) >= 0;
  rebuild();
  validate();
  markSaved();
  refreshPresetBox();
}

void ParameterEditor::markSaved() {
  saved_ = json();
  updateModified();
}

void ParameterEditor::updateModified() {
  const bool modified = json() != saved_;
  if (modified == modified_) return;
  modified_ = modified;
  refreshPresetBox();
  emit modifiedChanged(modified_);
}

void ParameterEditor::refreshPresetBox() {
  const QSignalBlocker block(presets_);
  // The extra first item names a source that is no preset (a file, or custom).
  if (presets_->count() > 0 && presets_->itemData(0).toString().isEmpty()) presets_->removeItem(0);
  for (int i = 0; i < presets_->count(); ++i) presets_->setItemText(i, presets_->itemData(i).toString());
  const QString mark = modified_ ? tr(kModifiedMark) : QString();
  const int preset = sourceIsPreset_ ? presets_->findData(source_) : -1;
  if (preset >= 0) {
    presets_->setItemText(preset, source_ + mark);
    presets_->setCurrentIndex(preset);
  } else {
    presets_->insertItem(0, (source_.isEmpty() ? tr("custom") : source_) + mark, QString());
    presets_->setCurrentIndex(0);
  }
}

QString ParameterEditor::presetText() const {
  return presets_->currentText();
}

bool ParameterEditor::confirmReplace() {
  if (!modified_) return true;
  if (confirmReplace_) return confirmReplace_();
  switch (askSaveChanges(this, tr("Unsaved changes"),
                         tr("The parameters have unsaved edits.\nSave the experiment first?"))) {
    case QMessageBox::Save: {
      const QString f = askSaveFileName(this, tr("Save experiment"), {}, tr("Experiment (*.json)"),
                                        QStringLiteral(".json"));
      return !f.isEmpty() && saveTo(f.toStdString());
    }
    case QMessageBox::Discard:
      return true;
    default:
      return false;
  }
}

void ParameterEditor::choosePreset(const QString& name) {
  if (!confirmReplace()) return refreshPresetBox();  // the form and the box stay as they were
  if (loadPreset(name)) emit presetLoaded(name);
}

bool ParameterEditor::loadPreset(const QString& name) {
  try {
    setExperiment(evolution::loadPreset(name.toStdString()), {}, name);
    return true;
  } catch (const Error& e) {
    banner_->setText(tr("Cannot load preset '%1': %2").arg(name, QString::fromStdString(e.what())));
    banner_->show();
    refreshPresetBox();
    return false;
  }
}

Json ParameterEditor::json() const {
  Json j = base_;
  for (const Field& f : fields_) {
    QString problem;
    if (auto v = readField(f, &problem)) j[nlohmann::json::json_pointer(f.pointer)] = *v;
  }
  return j;
}

bool ParameterEditor::validate() {
  clearErrors();
  bool typed = true;
  Json j = base_;
  for (const Field& f : fields_) {
    QString problem;
    if (auto v = readField(f, &problem)) {
      j[nlohmann::json::json_pointer(f.pointer)] = *v;
    } else {
      // Checked as it was, so that the other fields' problems are found too.
      showError(f.pointer, problem);
      typed = false;
    }
  }
  // What applies, and the cost, follow the form as decoded (with defaults for its bad values).
  std::optional<evolution::Experiment> decoded;
  for (const FieldError& f : evolution::experimentProblems(j, "experiment", baseDir_, &decoded))
    showError(f.path(), QString::fromStdString(f.reason()));
  std::optional<evolution::Experiment> result;
  if (typed && problems_.isEmpty()) {
    try {
      result = evolution::experimentFromJson(JsonCursor(j, "experiment"), baseDir_);
    } catch (const Error& e) {
      showError({}, QString::fromStdString(e.what()));
    }
  }
  if (!problems_.isEmpty()) {
    banner_->setText(problems_.size() == 1
                         ? tr("Fix this before saving or starting a run: %1").arg(problems_.front())
                         : tr("Fix these %1 problems before saving or starting a run:\n• %2")
                               .arg(problems_.size())
                               .arg(problems_.join(QStringLiteral("\n• "))));
    banner_->show();
  }
  if (decoded) updateApplicability(*decoded);
  valid_ = std::move(result);
  updateCost(valid_);
  emit validityChanged(valid_.has_value());
  return valid_.has_value();
}

int ParameterEditor::runThreads() {
  // A run evaluates on every core (RunController's default).
  return std::max(1, QThread::idealThreadCount());
}

void ParameterEditor::updateCost(const std::optional<evolution::Experiment>& e) {
  costed_ = e;
  if (!e) {
    cost_->setText(tr("Cost: fix the parameters to see what the run costs."));
    costWarning_->hide();
    costWarning_->clear();
    emit costChanged();
    return;
  }
  const evolution::RunCost c = evolution::runCost(*e);
  QString text = tr("Cost: %1 evaluations (μ %2 + λ %3 × %4 generations = %5 robots, × %6 trial(s)) of %7 s")
                     .arg(c.evaluations)
                     .arg(e->ea.mu)
                     .arg(e->ea.lambda)
                     .arg(e->ea.generations)
                     .arg(c.robots)
                     .arg(e->fitness.trials)
                     .arg(e->sim.seconds);
  if (e->learning.enabled)
    text += tr(", run before and after learning %1 episodes × %2 s per robot")
                .arg(e->learning.episodes)
                .arg(e->learning.episodeSeconds);
  text += tr(": %1 s simulated (%2).")
              .arg(QString::number(c.simulatedSeconds, 'f', 0), durationText(c.simulatedSeconds));
  costKey_ = SimulationSpeed::key(*e);
  const std::optional<double> speed = SimulationSpeed::instance().speed(costKey_);
  speed_ = speed.value_or(0.0);
  const int threads = runThreads();
  double wall = -1.0;
  if (!speed) {
    text += tr(" Measuring this computer's simulation speed…");
    SimulationSpeed::instance().request(*e);
  } else if (*speed <= 0.0) {
    text += tr(" (The speed could not be measured: these robots do not simulate.)");
  } else {
    wall = c.wallSeconds(*speed, threads);
    text += tr(" At the measured %1× real time per thread on %2 threads: about %3.")
                .arg(QString::number(*speed, 'f', 0))
                .arg(threads)
                .arg(durationText(wall));
  }
  cost_->setText(text);
  if (wall >= kHours) {
    QString warning = tr("⚠ This run would take about %1 on this computer.").arg(durationText(wall));
    if (e->learning.enabled) {
      const double share =
          100.0 * e->learning.episodes * e->learning.episodeSeconds /
          (2.0 * e->fitness.trials * e->sim.seconds + e->learning.episodes * e->learning.episodeSeconds);
      warning +=
          tr(" Lifetime learning is %1 % of the simulated time: fewer episodes or shorter ones cut it.")
              .arg(QString::number(share, 'f', 0));
    }
    costWarning_->setText(warning);
    costWarning_->show();
  } else {
    costWarning_->clear();
    costWarning_->hide();
  }
  emit costChanged();
}

QString ParameterEditor::costText() const {
  return cost_->text();
}

QString ParameterEditor::costWarning() const {
  return costWarning_->text();
}

void ParameterEditor::edited() {
  if (building_) return;
  validate();
  updateModified();
  emit experimentChanged();
}

bool ParameterEditor::saveTo(const std::filesystem::path& file) {
  if (!validate()) return false;
  try {
    evolution::saveExperiment(file, *valid_);
    markSaved();
    emit saved(QString::fromStdString(file.string()));
    return true;
  } catch (const Error& e) {
    banner_->setText(QString::fromStdString(e.what()));
    banner_->show();
    return false;
  }
}

QString ParameterEditor::generalError() const {
  return banner_->text();
}

}  // namespace recolab::widgets
