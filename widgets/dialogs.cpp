// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs.hpp"

#include <QFileDialog>

namespace recolab::widgets {

QString withExtension(const QString& file, const QString& extension) {
  if (file.isEmpty() || file.endsWith(extension, Qt::CaseInsensitive)) return file;
  return file + extension;
}

QString askSaveFileName(QWidget* parent, const QString& title, const QString& start, const QString& filter,
                        const QString& extension) {
  QFileDialog dialog(parent, title, start, filter);
  dialog.setAcceptMode(QFileDialog::AcceptSave);
  dialog.setFileMode(QFileDialog::AnyFile);
  // The dialog adds the suffix itself (and asks before overwriting the file so named); withExtension
  // covers names with another suffix ("run.v2" -> "run.v2.json").
  dialog.setDefaultSuffix(extension.mid(1));
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) return {};
  return withExtension(dialog.selectedFiles().front(), extension);
}

QString durationText(double seconds) {
  if (seconds < 0) return QObject::tr("estimating…");
  const long long s = std::llround(seconds);
  constexpr long long kMinute = 60, kHour = 3600, kDay = 86400;
  if (s < kMinute) return QObject::tr("%1 s").arg(s);
  if (s < kHour) return QObject::tr("%1 min %2 s").arg(s / kMinute).arg(s % kMinute);
  if (s < 2 * kDay) return QObject::tr("%1 h %2 min").arg(s / kHour).arg((s % kHour) / kMinute);
  return QObject::tr("%1 days %2 h").arg(s / kDay).arg((s % kDay) / kHour);
}

QMessageBox::StandardButton askSaveChanges(QWidget* parent, const QString& title, const QString& text) {
  QMessageBox box(QMessageBox::Warning, title, text,
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, parent);
  box.setDefaultButton(QMessageBox::Save);
  box.setEscapeButton(QMessageBox::Cancel);
  return static_cast<QMessageBox::StandardButton>(box.exec());
}

}  // namespace recolab::widgets
