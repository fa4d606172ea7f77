// SPDX-License-Identifier: GPL-3.0-or-later
// Export dialog: writes every selected format, and what it writes reads back as the same robot.

#include "export_dialog.hpp"

#include <QCheckBox>
#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "recolab/export/export.hpp"

using namespace recolab;
using recolab::widgets::ExportDialog;

namespace {
robot::Robot example(const char* name) {
  return robot::loadRobot(std::filesystem::path(RECOLAB_SOURCE_DIR) / "examples" / name);
}
std::filesystem::path path(const QString& s) {
  return std::filesystem::path(s.toStdString());
}
}  // namespace

class ExportDialogTest : public QObject {
  Q_OBJECT
 private slots:
  void writesJsonFormatsThatReadBack();
  void writesCadArduinoAndBom();
  void writesTheAssemblySheet();
  void exportsOnAWorkerThread();
  void reportsErrors();
};

void ExportDialogTest::writesJsonFormatsThatReadBack() {
  robot::Robot r = example("spider.json");
  r.provenance.id = 12;
  QTemporaryDir dir;
  ExportDialog dialog(r);
  dialog.setOutputDirectory(dir.path());
  dialog.cadBox()->setChecked(false);
  dialog.arduinoBox()->setChecked(false);
  dialog.bomBox()->setChecked(false);
  dialog.sheetBox()->setChecked(false);
  const QStringList written = dialog.exportSelected();
  QVERIFY2(dialog.lastError().isEmpty(), qPrintable(dialog.lastError()));
  const QString stem =
      QDir(dir.path()).absoluteFilePath(QString::fromStdString(exporter::safeName(r.name + "-12")));
  QCOMPARE(written, (QStringList{stem + ".robot.json", stem + ".robogen.json"}));
  // ReCoLab's format keeps everything; RoboGen's keeps body and brain.
  QCOMPARE(robot::loadRobot(path(written[0])), r);
  const robot::Robot robogen = robot::loadRobot(path(written[1]));
  QCOMPARE(body::preorder(robogen.body).size(), body::preorder(r.body).size());
  QCOMPARE(robogen.brain.neurons.size(), r.brain.neurons.size());
  QCOMPARE(robogen.brain.connections.size(), r.brain.connections.size());
}

void ExportDialogTest::writesCadArduinoAndBom() {
  const robot::Robot r = example("snake.json");
  QTemporaryDir dir;
  ExportDialog dialog(r);
  dialog.setOutputDirectory(dir.path());
  dialog.recolabJsonBox()->setChecked(false);
  dialog.robogenJsonBox()->setChecked(false);
  const QStringList written = dialog.exportSelected();
  QVERIFY2(dialog.lastError().isEmpty(), qPrintable(dialog.lastError()));
  const QString name = QString::fromStdString(exporter::safeName(r.name));
  const QDir out(dir.path());
  // Every file reported exists; the expected kinds are there.
  for (const QString& f : written) QVERIFY2(QFileInfo::exists(f), qPrintable(f));
  QVERIFY(QFileInfo::exists(out.filePath(name + "/" + name + ".ino")));
  QVERIFY(QFileInfo::exists(out.filePath(name + "/Makefile")));
  QVERIFY(QFileInfo::exists(out.filePath(name + "-cad/" + name + "-assembly.stl")));
  QVERIFY(QFileInfo::exists(out.filePath(name + "-bom.csv")));
  // One STL per printed piece, as the exporter's own list says.
  const auto pieces = exporter::printedPieces(r.body);
  const QStringList stls = QDir(out.filePath(name + "-cad")).entryList({"*.stl"}, QDir::Files);
  QCOMPARE(stls.size(), static_cast<int>(pieces.size()) + 1);  // + the assembly
  for (const auto& piece : pieces)
    QVERIFY(stls.contains(QString::fromStdString(piece.fileName(name.toStdString()))));
}

void ExportDialogTest::writesTheAssemblySheet() {
  // The sheet alone: its page and one picture per part plus the whole robot, each part named in a step.
  const robot::Robot r = example("spider.json");
  QTemporaryDir dir;
  ExportDialog dialog(r);
  dialog.setOutputDirectory(dir.path());
  QVERIFY(dialog.sheetBox()->isChecked());      // offered by default
  QVERIFY(!dialog.firmwareBox()->isChecked());  // building the sketch takes a minute: asked for
  for (QCheckBox* box : {dialog.recolabJsonBox(), dialog.robogenJsonBox(), dialog.cadBox(),
                         dialog.arduinoBox(), dialog.bomBox()})
    box->setChecked(false);
  const QStringList written = dialog.exportSelected();
  QVERIFY2(dialog.lastError().isEmpty(), qPrintable(dialog.lastError()));
  const QString name = QString::fromStdString(exporter::safeName(r.name));
  const QDir sheet(QDir(dir.path()).filePath(name + "-sheet"));
  QVERIFY(written.contains(sheet.filePath("index.html")));
  QFile page(sheet.filePath("index.html"));
  QVERIFY(page.open(QIODevice::ReadOnly));
  const QString html = QString::fromUtf8(page.readAll());
  const auto parts = body::preorder(r.body);
  for (const auto* part : parts)
    QVERIFY2(html.contains(QString::fromStdString(part->id)), qPrintable(QString::fromStdString(part->id)));
  QCOMPARE(sheet.entryList({"*.svg"}, QDir::Files).size(), static_cast<int>(parts.size()) + 1);
  QVERIFY(!QFileInfo::exists(QDir(dir.path()).filePath(name + "/" + name + ".ino")));  // no sketch asked for
}

void ExportDialogTest::exportsOnAWorkerThread() {
  const robot::Robot r = example("snake.json");
  QTemporaryDir dir;
  ExportDialog dialog(r);
  dialog.setOutputDirectory(dir.path());
  dialog.cadBox()->setChecked(false);
  QSignalSpy done(&dialog, &ExportDialog::exportFinished);
  dialog.startExport();
  QVERIFY(dialog.isBusy());
  QVERIFY(done.wait(60000));
  QVERIFY(!dialog.isBusy());
  QVERIFY2(done.front().at(1).toString().isEmpty(), qPrintable(done.front().at(1).toString()));
  const QStringList written = done.front().at(0).toStringList();
  QVERIFY(!written.isEmpty());
  for (const QString& f : written) QVERIFY2(QFileInfo::exists(f), qPrintable(f));
}

void ExportDialogTest::reportsErrors() {
  const robot::Robot r = example("snake.json");
  QTemporaryDir dir;
  ExportDialog dialog(r);
  dialog.setOutputDirectory(dir.path());
  for (QCheckBox* box : {dialog.recolabJsonBox(), dialog.robogenJsonBox(), dialog.cadBox(),
                         dialog.arduinoBox(), dialog.bomBox(), dialog.sheetBox()})
    box->setChecked(false);
  QVERIFY(dialog.exportSelected().isEmpty());
  QVERIFY(dialog.lastError().contains(QStringLiteral("no format")));

  // A directory that cannot be created (its parent is a file).
  QFile blocker(dir.filePath(QStringLiteral("file")));
  QVERIFY(blocker.open(QIODevice::WriteOnly));
  blocker.close();
  dialog.recolabJsonBox()->setChecked(true);
  dialog.setOutputDirectory(dir.filePath(QStringLiteral("file/sub")));
  QVERIFY(dialog.exportSelected().isEmpty());
  QVERIFY2(dialog.lastError().contains(QStringLiteral("cannot create")), qPrintable(dialog.lastError()));

  // A robot whose brain does not match its body: the JSON is written, the Arduino export names the problem.
  robot::Robot broken = r;
  broken.brain.neurons.pop_back();
  ExportDialog second(broken);
  second.setOutputDirectory(dir.path());
  second.cadBox()->setChecked(false);
  second.bomBox()->setChecked(false);
  second.sheetBox()->setChecked(false);
  second.robogenJsonBox()->setChecked(false);
  second.exportSelected();
  QVERIFY(!second.lastError().isEmpty());
}

QTEST_MAIN(ExportDialogTest)
#include "export_dialog_test.moc"
