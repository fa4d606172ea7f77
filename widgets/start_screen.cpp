// SPDX-License-Identifier: GPL-3.0-or-later
#include "start_screen.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>

#include "recolab/evolution/experiment.hpp"

namespace recolab::widgets {

namespace {
constexpr const char* kRecentKey = "recentFiles";
}

StartScreen::StartScreen(QWidget* parent) : QWidget(parent) {
  auto* grid = new QGridLayout(this);
  auto* title =
      new QLabel(tr("<h1>ReCoLab</h1><p>Co-evolve the bodies and brains of modular robots, with "
                    "optional lifetime learning (ReCoAl).</p>"));
  grid->addWidget(title, 0, 0, 1, 2);

  grid->addWidget(new QLabel(tr("<b>New experiment from a preset</b>")), 1, 0);
  presets_ = new QListWidget;
  for (const std::string& name : evolution::presetNames()) presets_->addItem(QString::fromStdString(name));
  if (presets_->count() == 0) presets_->addItem(tr("default (built-in)"));
  grid->addWidget(presets_, 2, 0);
  auto* create = new QPushButton(tr("Create"));
  grid->addWidget(create, 3, 0);
  const auto emitPreset = [this] {
    if (auto* item = presets_->currentItem() ? presets_->currentItem() : presets_->item(0))
      emit newFromPreset(item->text().section(QLatin1Char(' '), 0, 0));
  };
  connect(create, &QPushButton::clicked, this, emitPreset);
  connect(presets_, &QListWidget::itemActivated, this, emitPreset);

  grid->addWidget(new QLabel(tr("<b>Recent files</b>")), 1, 1);
  recent_ = new QListWidget;
  grid->addWidget(recent_, 2, 1);
  connect(recent_, &QListWidget::itemActivated, this,
          [this](QListWidgetItem* item) { emit openRequested(item->data(Qt::UserRole).toString()); });
  auto* open = new QPushButton(tr("Open experiment or run database…"));
  grid->addWidget(open, 3, 1);
  connect(open, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(
        this, tr("Open"), {}, tr("Experiments, arenas and runs (*.json *.db);;All files (*)"));
    if (!f.isEmpty()) emit openRequested(f);
  });
  grid->setRowStretch(2, 1);
  refresh();
}

void StartScreen::refresh() {
  recent_->clear();
  for (const QString& f : recentFiles()) {
    auto* item = new QListWidgetItem(
        QStringLiteral("%1 — %2").arg(QFileInfo(f).fileName(), QFileInfo(f).absolutePath()));
    item->setData(Qt::UserRole, f);
    recent_->addItem(item);
  }
}

void StartScreen::addRecentFile(const QString& file) {
  QSettings settings;
  QStringList files = settings.value(kRecentKey).toStringList();
  const QString absolute = QFileInfo(file).absoluteFilePath();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecent) files.removeLast();
  settings.setValue(kRecentKey, files);
}

void StartScreen::removeRecentFile(const QString& file) {
  QSettings settings;
  QStringList files = settings.value(kRecentKey).toStringList();
  files.removeAll(file);
  files.removeAll(QFileInfo(file).absoluteFilePath());
  settings.setValue(kRecentKey, files);
}

QStringList StartScreen::recentFiles() {
  return QSettings().value(kRecentKey).toStringList();
}

}  // namespace recolab::widgets
