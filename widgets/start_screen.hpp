// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The start screen: a new experiment from a preset, or open an experiment file or a run database; the
// recently opened files (remembered with QSettings) are one click away.

#include <QWidget>

class QListWidget;

namespace recolab::widgets {

class StartScreen : public QWidget {
  Q_OBJECT
 public:
  explicit StartScreen(QWidget* parent = nullptr);

  /// Remembers `file` as most recently used (keeps kMaxRecent entries).
  static void addRecentFile(const QString& file);
  static QStringList recentFiles();
  /// Forgets `file` (e.g. it no longer exists).
  static void removeRecentFile(const QString& file);
  static constexpr int kMaxRecent = 10;

  /// Reloads the recent-file list from the settings.
  void refresh();
  QListWidget* presetList() const { return presets_; }
  QListWidget* recentList() const { return recent_; }

 signals:
  void newFromPreset(const QString& preset);
  /// An experiment (.json) or a run database (.db) to open.
  void openRequested(const QString& file);

 private:
  QListWidget* presets_ = nullptr;
  QListWidget* recent_ = nullptr;
};

}  // namespace recolab::widgets
