// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The small dialogs every view shares: a save-file dialog that adds the file type's extension when the name
// typed has none, and the "unsaved changes" question (Save / Discard / Cancel).

#include <QMessageBox>
#include <QString>

class QWidget;

namespace recolab::widgets {

/// `file` ending in `extension` (".json", ".db"): appended unless the name already ends with it (case
/// ignored). An empty name stays empty.
QString withExtension(const QString& file, const QString& extension);

/// Asks (a modal QFileDialog) for a file to save to, starting at `start` (a directory or a file name); the
/// name chosen ends in `extension` (".json"). Empty if cancelled.
QString askSaveFileName(QWidget* parent, const QString& title, const QString& start, const QString& filter,
                        const QString& extension);

/// A duration for people: "42 s", "3 min 5 s", "2 h 10 min", "3 days 4 h"; "estimating…" when negative.
QString durationText(double seconds);

/// Asks whether to save unsaved changes first: QMessageBox::Save, Discard or Cancel.
QMessageBox::StandardButton askSaveChanges(QWidget* parent, const QString& title, const QString& text);

}  // namespace recolab::widgets
