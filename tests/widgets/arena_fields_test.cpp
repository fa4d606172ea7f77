// SPDX-License-Identifier: GPL-3.0-or-later
// Arena fields: a goal's, the start's and a light's position (and a light's height and intensity) are typed
// in the arena editor's fields, each one undoable edit of the arena, over the ranges the arena file has; the
// view shows the scene position under the mouse in metres and zooms with the wheel.

#include <QDoubleSpinBox>
#include <QGraphicsView>
#include <QLabel>
#include <QLineEdit>
#include <QWheelEvent>
#include <QtTest>

#include "arena_editor.hpp"
#include "arena_scene.hpp"

using recolab::widgets::ArenaEditor;
using recolab::widgets::ArenaSelection;

namespace {

/// Types `text` into spin box `name` of `editor` and presses Return, as a user would.
void type(ArenaEditor& editor, const char* name, const QString& text) {
  auto* box = editor.findChild<QDoubleSpinBox*>(QString::fromLatin1(name));
  QVERIFY2(box, name);
  QVERIFY2(box->isVisible(), name);
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}

recolab::arena::Arena testArena() {
  recolab::arena::Arena a;
  a.sizeX = a.sizeY = 4.0;
  a.goals.push_back({"A", 0.5, 0.5, 0.1});
  a.lights.push_back(recolab::arena::Light{});
  return a;
}

class ArenaFieldsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { QLocale::setDefault(QLocale::c()); }

  void typingAGoalsXMovesIt() {
    ArenaEditor editor;
    editor.resize(900, 600);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    editor.setArena(testArena());
    editor.select({ArenaSelection::Kind::Goal, 0});
    type(editor, "goalX", QStringLiteral("1.25"));
    QCOMPARE(editor.arena().goals[0].x, 1.25);
    type(editor, "goalY", QStringLiteral("-0.75"));
    QCOMPARE(editor.arena().goals[0].y, -0.75);
    QCOMPARE(editor.arena().goals[0].name, std::string("A"));
    QVERIFY(editor.isModified());
    editor.undoStack()->undo();
    QCOMPARE(editor.arena().goals[0].y, 0.5);
    QCOMPARE(editor.arena().goals[0].x, 1.25);

    // A position outside the arena is refused, and said so.
    type(editor, "goalX", QStringLiteral("9"));
    QCOMPARE(editor.arena().goals[0].x, 1.25);
    QVERIFY2(editor.statusText().contains(QStringLiteral("outside")), qPrintable(editor.statusText()));
  }

  void typingTheStartAndALightMovesThem() {
    ArenaEditor editor;
    editor.resize(900, 600);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    editor.setArena(testArena());
    editor.select({ArenaSelection::Kind::Start, 0});
    type(editor, "startX", QStringLiteral("-1.5"));
    type(editor, "startY", QStringLiteral("0.4"));
    QCOMPARE(editor.arena().start().x, -1.5);
    QCOMPARE(editor.arena().start().y, 0.4);

    editor.select({ArenaSelection::Kind::Light, 0});
    type(editor, "lightX", QStringLiteral("1"));
    type(editor, "lightY", QStringLiteral("-1"));
    type(editor, "lightZ", QStringLiteral("0.8"));
    type(editor, "lightIntensity", QStringLiteral("2.5"));
    const recolab::arena::Light& light = editor.arena().lights[0];
    QCOMPARE(light.x, 1.0);
    QCOMPARE(light.y, -1.0);
    QCOMPARE(light.z, 0.8);
    QCOMPARE(light.intensity, 2.5);
  }

  // The fields take the ranges the arena file has (recolab::arena::arenaNumbers()): an arena larger and a
  // light brighter than a hand-picked limit keep what their file says when another field is edited.
  void editingAFieldKeepsTheOthersAsTheFileHasThem() {
    ArenaEditor editor;
    editor.resize(900, 600);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    recolab::arena::Arena a = testArena();
    a.sizeX = a.sizeY = 120.0;
    a.lights[0].intensity = 5000.0;
    a.lights[0].z = 60.0;
    a.goals[0].radius = 2.5;
    editor.setArena(a);
    editor.select({ArenaSelection::Kind::Light, 0});
    type(editor, "lightX", QStringLiteral("40"));
    const recolab::arena::Light& light = editor.arena().lights[0];
    QCOMPARE(light.x, 40.0);
    QCOMPARE(light.intensity, 5000.0);
    QCOMPARE(light.z, 60.0);
    editor.select({ArenaSelection::Kind::Goal, 0});
    type(editor, "goalX", QStringLiteral("-30"));
    QCOMPARE(editor.arena().goals[0].x, -30.0);
    QCOMPARE(editor.arena().goals[0].radius, 2.5);
    QCOMPARE(editor.arena().sizeX, 120.0);
  }

  void cursorLabelShowsTheScenePositionUnderTheMouse() {
    ArenaEditor editor;
    editor.resize(900, 600);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    editor.setArena(testArena());
    QWidget* viewport = editor.view()->viewport();
    const QPoint at = viewport->rect().center() + QPoint(40, -25);
    QTest::mouseMove(viewport, at);
    QTRY_VERIFY(!editor.cursorLabel()->text().isEmpty());
    const QPointF m = recolab::widgets::fromScene(editor.view()->mapToScene(at));
    QCOMPARE(editor.cursorLabel()->text(),
             QStringLiteral("x = %1 m, y = %2 m").arg(m.x(), 0, 'f', 3).arg(m.y(), 0, 'f', 3));
    QVERIFY(m.x() > 0 && m.y() > 0);                            // right of and above the centre: +x, +y
    if (qEnvironmentVariableIsSet("RECOLAB_SCREENSHOT_DIR")) {  // for a look at the fields and the label
      editor.select({ArenaSelection::Kind::Light, 0});
      editor.grab().save(qEnvironmentVariable("RECOLAB_SCREENSHOT_DIR") +
                         QStringLiteral("/arena-fields.png"));
    }
  }

  void wheelZoomsTheView() {
    ArenaEditor editor;
    editor.resize(900, 600);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    QWidget* viewport = editor.view()->viewport();
    const double fitted = editor.view()->transform().m11();
    const QPointF at = viewport->rect().center();
    QWheelEvent in(at, viewport->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                   Qt::NoScrollPhase, false);
    QApplication::sendEvent(viewport, &in);
    QVERIFY2(editor.view()->transform().m11() > fitted * 1.1,
             qPrintable(QString::number(editor.view()->transform().m11() / fitted)));
    QWheelEvent out(at, viewport->mapToGlobal(at), QPoint(), QPoint(0, -2400), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
    QApplication::sendEvent(viewport, &out);
    QVERIFY(editor.view()->transform().m11() >= fitted * 0.49);  // no further out than half the fit
  }
};

}  // namespace

QTEST_MAIN(ArenaFieldsTest)
#include "arena_fields_test.moc"
