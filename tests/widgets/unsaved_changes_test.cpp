// SPDX-License-Identifier: GPL-3.0-or-later
// No lost work: quitting, opening another file or starting a new experiment with unsaved parameter or arena
// edits asks Save / Discard / Cancel first (Cancel keeps everything), the title marks the edits ([*]), a
// file name typed without extension is saved with it (.json, .db), and a run database that exists already
// offers Overwrite / Choose another name instead of only refusing. The real dialogs are answered from a
// timer while they run their own event loop.

#include <QFileDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QPointer>
#include <QPushButton>
#include <QTemporaryDir>
#include <QToolBar>
#include <QtTest>
#include <functional>
#include <memory>

#include "arena_editor.hpp"
#include "dialogs.hpp"
#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "run_controller.hpp"
#include "run_panel.hpp"
#include "support/experiments.hpp"
#include "support/gui.hpp"

using recolab::widgets::MainWindow;

namespace {

constexpr int kRunTimeoutMs = 120'000;
constexpr int kPollMs = 20;

recolab::evolution::Experiment tinyExperiment(const std::string& name) {
  return recolab::test::tinyExperiment(
      {.name = name, .generations = 1, .minParts = 1, .maxParts = 2, .seconds = 0.5});
}

/// Runs `act` on the next modal dialog of type T to appear (from inside its event loop).
template <class T>
void whenShown(std::function<void(T*)> act) {
  auto* poll = new QTimer;
  QObject::connect(poll, &QTimer::timeout, [poll, act] {
    auto* dialog = qobject_cast<T*>(QApplication::activeModalWidget());
    if (!dialog) return;
    poll->stop();
    poll->deleteLater();
    act(dialog);
  });
  poll->start(kPollMs);
}

/// Presses `button` in the next message box; its text goes to `*text`.
void answer(QMessageBox::StandardButton button, QString* text = nullptr) {
  whenShown<QMessageBox>([button, text](QMessageBox* box) {
    if (text) *text = box->text();
    box->button(button)->click();
  });
}

/// Presses the button labelled `label` in the next message box.
void answer(const QString& label, QString* text = nullptr) {
  whenShown<QMessageBox>([label, text](QMessageBox* box) {
    if (text) *text = box->text();
    for (QAbstractButton* b : box->buttons())
      if (b->text() == label) {
        b->click();
        return;
      }
    box->reject();  // no such button: the test fails on what follows
  });
}

/// Types `file` into the next file dialog and accepts it (again, until that dialog closes). Never touches
/// another dialog.
void chooseFile(const QString& file) {
  auto* poll = new QTimer;
  auto target = std::make_shared<QPointer<QFileDialog>>();
  auto acted = std::make_shared<bool>(false);
  QObject::connect(poll, &QTimer::timeout, [poll, target, acted, file] {
    if (*acted && (target->isNull() || !(*target)->isVisible())) {
      poll->stop();
      poll->deleteLater();
      return;
    }
    if (!*acted) {
      *target = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (target->isNull()) return;
      *acted = true;
    }
    // selectFile() leaves the name field alone while it has the focus: type the name there too.
    (*target)->selectFile(file);
    if (auto* name = (*target)->findChild<QLineEdit*>(QStringLiteral("fileNameEdit")))
      name->setText(QFileInfo(file).fileName());
    QMetaObject::invokeMethod(target->data(), "accept");
  });
  poll->start(kPollMs);
}

class UnsavedChangesTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { recolab::test::useTestSettings(QStringLiteral("unsaved_changes_test")); }

  void quittingWithUnsavedParameterEditsAsks() {
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    QVERIFY(!window.isWindowModified());
    QVERIFY(window.windowTitle().contains(QStringLiteral("[*]")));
    QVERIFY(window.parameterEditor()->setField(QStringLiteral("/ea/mu"), QStringLiteral("7")));
    QVERIFY(window.hasUnsavedChanges());
    QVERIFY(window.isWindowModified());

    QString asked;
    answer(QMessageBox::Cancel, &asked);
    QVERIFY(!window.close());
    QVERIFY2(asked.contains(QStringLiteral("unsaved")), qPrintable(asked));
    QVERIFY(window.isVisible());

    answer(QMessageBox::Discard);
    QVERIFY(window.close());
    QVERIFY(!window.isVisible());

    // Edited back to what was loaded: nothing to ask.
    MainWindow again;
    again.show();
    again.newFromPreset(QStringLiteral("default"));
    const QString mu = again.parameterEditor()->fieldText(QStringLiteral("/ea/mu"));
    again.parameterEditor()->setField(QStringLiteral("/ea/mu"), QStringLiteral("7"));
    again.parameterEditor()->setField(QStringLiteral("/ea/mu"), mu);
    QVERIFY(!again.isWindowModified());
    QVERIFY(again.close());
  }

  void cancelKeepsTheEdits() {
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    window.parameterEditor()->setField(QStringLiteral("/ea/mu"), QStringLiteral("7"));
    // An arena edit too: a goal added in the arena editor.
    recolab::arena::Arena arena = window.arenaEditor()->arena();
    arena.goals.push_back({"Z", 0.25, 0.25, 0.1});
    window.arenaEditor()->applyEdit(arena, QStringLiteral("Add goal"));
    QVERIFY(window.arenaEditor()->isModified());

    QString asked;
    answer(QMessageBox::Cancel, &asked);
    QVERIFY(!window.openFile(QStringLiteral(RECOLAB_SOURCE_DIR "/presets/ch4.json")));
    QVERIFY2(asked.contains(QStringLiteral("the parameters and the arena")), qPrintable(asked));
    answer(QMessageBox::Cancel);
    window.newFromPreset(QStringLiteral("ch3"));
    QCOMPARE(window.parameterEditor()->fieldText(QStringLiteral("/ea/mu")), QStringLiteral("7"));
    QVERIFY(window.arenaEditor()->arena().findGoal("Z"));
    QVERIFY(window.isWindowModified());

    // Discard: the other file opens, and nothing is modified any more.
    answer(QMessageBox::Discard);
    QVERIFY(window.openFile(QStringLiteral(RECOLAB_SOURCE_DIR "/presets/ch4.json")));
    QVERIFY(!window.arenaEditor()->arena().findGoal("Z"));
    QVERIFY(!window.isWindowModified());
  }

  void savedExperimentGetsJsonExtension() {
    QCOMPARE(recolab::widgets::withExtension(QStringLiteral("a/run"), QStringLiteral(".db")),
             QStringLiteral("a/run.db"));
    QCOMPARE(recolab::widgets::withExtension(QStringLiteral("a/run.DB"), QStringLiteral(".db")),
             QStringLiteral("a/run.DB"));
    QCOMPARE(recolab::widgets::withExtension(QStringLiteral("exp.v2"), QStringLiteral(".json")),
             QStringLiteral("exp.v2.json"));

    QTemporaryDir dir;
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    window.parameterEditor()->setField(QStringLiteral("/ea/mu"), QStringLiteral("7"));
    // Quitting: Save, a name without extension: saved as mine.json, then the window closes.
    answer(QMessageBox::Save);
    chooseFile(dir.filePath(QStringLiteral("mine")));
    QVERIFY(window.close());
    const QString saved = dir.filePath(QStringLiteral("mine.json"));
    QVERIFY2(QFileInfo::exists(saved), qPrintable(QDir(dir.path()).entryList().join(' ')));
    QCOMPARE(recolab::evolution::loadExperiment(saved.toStdString()).ea.mu, 7);
    QVERIFY(!window.isWindowModified());

    // Cancelling the file dialog after "Save" keeps the window and its edits.
    MainWindow other;
    other.show();
    other.newFromPreset(QStringLiteral("default"));
    other.parameterEditor()->setField(QStringLiteral("/ea/mu"), QStringLiteral("9"));
    answer(QMessageBox::Save);
    whenShown<QFileDialog>([](QFileDialog* d) { d->reject(); });
    QVERIFY(!other.close());
    QVERIFY(other.isWindowModified());

    // The arena editor's own Save: arena.json.
    chooseFile(dir.filePath(QStringLiteral("arena")));
    QAction* save = nullptr;
    for (QAction* a : other.arenaEditor()->toolBar()->actions())
      if (a->text() == QStringLiteral("Save…")) save = a;
    QVERIFY(save);
    save->trigger();
    QVERIFY(QFileInfo::exists(dir.filePath(QStringLiteral("arena.json"))));
    answer(QMessageBox::Discard);
    QVERIFY(other.close());
  }

  void existingRunDatabaseOffersOverwrite() {
    QTemporaryDir dir;
    const QString db = dir.filePath(QStringLiteral("taken.db"));
    {
      recolab::widgets::RunController first;
      first.setThreads(1);
      QVERIFY(first.start(tinyExperiment("first"), db, false));
      QVERIFY(first.waitForFinished(kRunTimeoutMs));
    }
    MainWindow window;
    window.show();
    window.controller().setThreads(1);
    window.parameterEditor()->setExperiment(tinyExperiment("second"));
    recolab::widgets::RunPanel* panel = window.runPanel();

    // Cancel: not started, and the run bar says why.
    panel->setDatabaseFile(db);
    QString asked;
    answer(QMessageBox::Cancel, &asked);
    QVERIFY(!panel->startRun());
    QVERIFY2(asked.contains(QStringLiteral("exists already")), qPrintable(asked));
    QVERIFY2(panel->statusText().contains(QStringLiteral("exists already")), qPrintable(panel->statusText()));
    QCOMPARE(recolab::widgets::readRunHistory(db).experiment.name, std::string("first"));

    // Overwrite: the new run replaces the stored one.
    panel->setDatabaseFile(db);
    answer(QStringLiteral("Overwrite"));
    QVERIFY(panel->startRun());
    QVERIFY(window.controller().waitForFinished(kRunTimeoutMs));
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    QCOMPARE(recolab::widgets::readRunHistory(db).experiment.name, std::string("second"));

    // Choose another name: a save dialog; the name typed gets .db.
    window.parameterEditor()->setExperiment(tinyExperiment("third"));
    panel->setDatabaseFile(db);
    answer(QStringLiteral("Choose another name…"));
    chooseFile(dir.filePath(QStringLiteral("fresh")));
    QVERIFY(panel->startRun());
    QVERIFY(window.controller().waitForFinished(kRunTimeoutMs));
    QTRY_VERIFY_WITH_TIMEOUT(!window.controller().active(), kRunTimeoutMs);
    QCOMPARE(recolab::widgets::readRunHistory(dir.filePath(QStringLiteral("fresh.db"))).experiment.name,
             std::string("third"));
    QCOMPARE(recolab::widgets::readRunHistory(db).experiment.name, std::string("second"));
  }
};

}  // namespace

QTEST_MAIN(UnsavedChangesTest)
#include "unsaved_changes_test.moc"
