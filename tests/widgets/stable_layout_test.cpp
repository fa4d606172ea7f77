// SPDX-License-Identifier: GPL-3.0-or-later
// No moving targets: the arena toolbar does not reflow when Undo/Redo would name another edit (a second
// click on "Rotate" hit another button), a message appearing below the arena view neither moves nor
// re-fits the view (a goal dragged there landed 0.22 m off), and the main window starts no larger than the
// screen.

#include <QGraphicsView>
#include <QScreen>
#include <QToolBar>
#include <QToolButton>
#include <QtTest>

#include "arena_editor.hpp"
#include "main_window.hpp"
#include "support/gui.hpp"

using recolab::widgets::ArenaEditor;
using recolab::widgets::MainWindow;

namespace {

/// Every toolbar button's geometry, in window coordinates, by its action's text.
std::map<QString, QRect> buttonGeometries(const QToolBar& bar) {
  std::map<QString, QRect> out;
  for (QAction* a : bar.actions()) {
    QWidget* w = bar.widgetForAction(a);
    if (!w || a->isSeparator()) continue;
    out[a->text()] = QRect(w->mapTo(bar.window(), QPoint(0, 0)), w->size());
  }
  return out;
}

QRect viewGeometry(const ArenaEditor& editor) {
  const QGraphicsView* v = editor.view();
  return {v->mapTo(v->window(), QPoint(0, 0)), v->size()};
}

class StableLayoutTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { recolab::test::useTestSettings(QStringLiteral("stable_layout_test")); }

  void undoLabelDoesNotMoveTheToolbar() {
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    QVERIFY(window.showView(QStringLiteral("arena")));
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ArenaEditor* editor = window.arenaEditor();
    QToolBar* bar = editor->toolBar();
    const auto before = buttonGeometries(*bar);
    QVERIFY(before.count(QStringLiteral("Undo")) && before.count(QStringLiteral("Rotate +15°")));

    recolab::arena::Arena moved = editor->arena();
    QVERIFY(!moved.goals.empty());
    moved.goals.front().x += 0.1;
    editor->applyEdit(moved, QStringLiteral("Move goal"));
    QApplication::processEvents();
    QCOMPARE(buttonGeometries(*bar), before);
    QAction* undo = nullptr;
    for (QAction* a : bar->actions())
      if (a->text() == QStringLiteral("Undo")) undo = a;
    QVERIFY(undo && undo->isEnabled());
    QVERIFY2(undo->toolTip().contains(QStringLiteral("Move goal")), qPrintable(undo->toolTip()));

    undo->trigger();  // and "Redo Move goal" appears
    QApplication::processEvents();
    QCOMPARE(buttonGeometries(*bar), before);
    QVERIFY(!undo->isEnabled());
  }

  void errorTextDoesNotMoveTheArenaView() {
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    QVERIFY(window.showView(QStringLiteral("arena")));
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ArenaEditor* editor = window.arenaEditor();
    QApplication::processEvents();
    const QRect geometry = viewGeometry(*editor);
    const QTransform transform = editor->view()->transform();

    // An edit the core refuses, with a long message: a goal with a long name outside the arena.
    recolab::arena::Arena bad = editor->arena();
    bad.goals.push_back({std::string(300, 'g'), bad.sizeX * 3, 0.0, 0.1});
    editor->applyEdit(bad, QStringLiteral("Add goal"));
    QVERIFY2(editor->statusText().startsWith(QStringLiteral("Not applied")),
             qPrintable(editor->statusText()));
    QTest::qWait(50);  // layouts settle
    QCOMPARE(viewGeometry(*editor), geometry);
    QCOMPARE(editor->view()->transform(), transform);
    QVERIFY(window.width() <= window.screen()->availableGeometry().width());
  }

  void windowFitsTheScreen() {
    MainWindow window;
    window.show();
    window.newFromPreset(QStringLiteral("default"));
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    const QRect available = window.screen()->availableGeometry();
    for (const char* view : {"arena", "parameters", "population", "plots", "genealogy", "study"}) {
      QVERIFY(window.showView(QString::fromLatin1(view)));
      QApplication::processEvents();
      QVERIFY2(window.frameGeometry().width() <= available.width() &&
                   window.frameGeometry().height() <= available.height(),
               qPrintable(QStringLiteral("%1: %2x%3 on a %4x%5 screen")
                              .arg(QString::fromLatin1(view))
                              .arg(window.frameGeometry().width())
                              .arg(window.frameGeometry().height())
                              .arg(available.width())
                              .arg(available.height())));
    }
  }
};

}  // namespace

QTEST_MAIN(StableLayoutTest)
#include "stable_layout_test.moc"
