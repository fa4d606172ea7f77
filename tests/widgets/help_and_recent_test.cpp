// SPDX-License-Identifier: GPL-3.0-or-later
// Help menu and File > Recent: Recent lists a saved experiment and reopens it (a file gone since is dropped
// with a message), Help > About names the version and the physics revision, Help > Guide shows the shipped
// guide (or says where it is when it is not installed).

#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QtTest>

#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "recolab/common/paths.hpp"
#include "recolab/sim/simulation.hpp"
#include "start_screen.hpp"
#include "support/gui.hpp"

using recolab::widgets::MainWindow;

namespace {

constexpr int kPollMs = 20;

QAction* recentEntry(MainWindow& window, const QString& file) {
  window.refreshRecentMenu();
  for (QAction* a : window.recentMenu()->actions())
    if (a->data().toString() == QFileInfo(file).absoluteFilePath()) return a;
  return nullptr;
}

QAction* menuEntry(MainWindow& window, const QString& menu, const QString& entry) {
  for (QAction* m : window.menuBar()->actions())
    if (m->text().remove(QLatin1Char('&')) == menu && m->menu())
      for (QAction* a : m->menu()->actions())
        if (a->text().remove(QLatin1Char('&')) == entry) return a;
  return nullptr;
}

class HelpAndRecentTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    recolab::test::useTestSettings(QStringLiteral("help_and_recent_test"));
    QSettings().clear();
  }

  void recentMenuListsASavedExperimentAndReopensIt() {
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("remembered.json"));
    {
      MainWindow window;
      window.newFromPreset(QStringLiteral("default"));
      window.parameterEditor()->setField(QStringLiteral("/name"), QStringLiteral("remembered"));
      QVERIFY(window.parameterEditor()->saveTo(file.toStdString()));
      QVERIFY(recentEntry(window, file));
    }
    MainWindow window;
    window.newFromPreset(QStringLiteral("ch3"));
    QAction* entry = recentEntry(window, file);
    QVERIFY(entry);
    QVERIFY2(entry->text().startsWith(QStringLiteral("remembered.json")), qPrintable(entry->text()));
    entry->trigger();
    QCOMPARE(window.parameterEditor()->experiment()->name, std::string("remembered"));
    QVERIFY(window.windowTitle().contains(QStringLiteral("remembered")));

    // At most ten entries, the newest first.
    for (int i = 0; i < 12; ++i)
      recolab::widgets::StartScreen::addRecentFile(dir.filePath(QStringLiteral("other%1.json").arg(i)));
    window.refreshRecentMenu();
    QCOMPARE(window.recentMenu()->actions().size(), 10);
    QVERIFY(window.recentMenu()->actions().front()->text().startsWith(QStringLiteral("other11.json")));

    // A file deleted since: dropped from the list, with a message.
    QStringList errors;
    window.setErrorReporter([&](const QString&, const QString& text) { errors << text; });
    QAction* gone = recentEntry(window, dir.filePath(QStringLiteral("other11.json")));
    QVERIFY(gone);
    gone->trigger();
    QCOMPARE(errors.size(), 1);
    QVERIFY2(errors.front().contains(QStringLiteral("no longer exists")), qPrintable(errors.front()));
    QVERIFY(!recentEntry(window, dir.filePath(QStringLiteral("other11.json"))));
  }

  void aboutNamesTheVersionAndPhysicsRevision() {
    const QString about = MainWindow::aboutText();
    QVERIFY2(about.contains(QString::fromLatin1(recolab::version())), qPrintable(about));
    QVERIFY2(about.contains(QStringLiteral("Physics revision %1").arg(recolab::sim::kPhysicsRevision)),
             qPrintable(about));

    // Help > About shows it.
    MainWindow window;
    window.show();
    QAction* action = menuEntry(window, QStringLiteral("Help"), QStringLiteral("About ReCoLab"));
    QVERIFY(action);
    QString shown;
    QTimer poll;
    connect(&poll, &QTimer::timeout, [&] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      poll.stop();
      shown = box->text();
      box->accept();
    });
    poll.start(kPollMs);
    action->trigger();
    QCOMPARE(shown, about);
  }

  void guideShowsTheShippedDocument() {
    QVERIFY(!MainWindow::documentFile(QStringLiteral("guide.md")).isEmpty());
    QVERIFY(!MainWindow::documentFile(QStringLiteral("formats.md")).isEmpty());
    MainWindow window;
    window.show();
    QAction* guide = menuEntry(window, QStringLiteral("Help"), QStringLiteral("Guide"));
    QVERIFY(guide);
    guide->trigger();
    auto* viewer = window.findChild<QDialog*>(QStringLiteral("documentViewer"));
    QVERIFY(viewer);
    QVERIFY(viewer->isVisible());
    auto* browser = viewer->findChild<QTextBrowser*>();
    QVERIFY(browser);
    QVERIFY2(browser->toPlainText().size() > 200, qPrintable(browser->toPlainText().left(200)));
    viewer->close();

    // Not installed and no source tree: a message saying where the document is, no viewer.
    qputenv("RECOLAB_NO_SOURCE_DATA", "1");
    qputenv("RECOLAB_DATA_DIR", QFile::encodeName(QDir::tempPath() + QStringLiteral("/recolab-no-docs")));
    if (MainWindow::documentFile(QStringLiteral("guide.md")).isEmpty()) {
      QStringList errors;
      window.setErrorReporter([&](const QString&, const QString& text) { errors << text; });
      QVERIFY(!window.showDocument(QStringLiteral("guide.md")));
      QCOMPARE(errors.size(), 1);
      QVERIFY2(errors.front().contains(QStringLiteral("docs/guide.md is not installed")),
               qPrintable(errors.front()));
    }
    qunsetenv("RECOLAB_NO_SOURCE_DATA");
    qunsetenv("RECOLAB_DATA_DIR");
  }
};

}  // namespace

QTEST_MAIN(HelpAndRecentTest)
#include "help_and_recent_test.moc"
