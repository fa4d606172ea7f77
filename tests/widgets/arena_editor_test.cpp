// SPDX-License-Identifier: GPL-3.0-or-later
// Arena editor driven by simulated mouse events on the view's viewport: the arena JSON it produces must hold
// the snapped metric positions that were clicked, moves, goals and lights; undo must restore exactly the
// previous arena; the live A* preview must find open goals and flag enclosed ones.

#include "arena_editor.hpp"

#include <QElapsedTimer>
#include <QGraphicsView>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "recolab/arena/arena.hpp"

using recolab::widgets::ArenaEditor;
using recolab::widgets::ArenaSelection;

namespace {

constexpr double kTol = 1e-9;  // snapped values are exact multiples of the step (up to rounding)

class ArenaEditorTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<ArenaEditor> editor_;

  // The viewport pixel showing the metric point (x, y).
  QPoint pixel(double x, double y) const {
    return editor_->view()->mapFromScene(recolab::widgets::toScene(x, y));
  }
  QWidget* viewport() const { return editor_->view()->viewport(); }
  void click(double x, double y) { QTest::mouseClick(viewport(), Qt::LeftButton, {}, pixel(x, y)); }
  void drag(double x0, double y0, double x1, double y1) {
    QTest::mousePress(viewport(), Qt::LeftButton, {}, pixel(x0, y0));
    constexpr int kSteps = 5;  // intermediate moves, as a real drag produces
    for (int k = 1; k <= kSteps; ++k) {
      const double t = static_cast<double>(k) / kSteps;
      QTest::mouseMove(viewport(), pixel(x0 + t * (x1 - x0), y0 + t * (y1 - y0)));
    }
    QTest::mouseRelease(viewport(), Qt::LeftButton, {}, pixel(x1, y1));
  }
  recolab::Json json() const { return recolab::arena::toJson(editor_->arena()); }
  bool waitForPaths() {
    return QTest::qWaitFor([&] { return !editor_->planning(); }, 5000);
  }

 private slots:
  void init() {
    editor_ = std::make_unique<ArenaEditor>();
    editor_->resize(1000, 800);
    editor_->show();
    QVERIFY(QTest::qWaitForWindowExposed(editor_.get()));
    editor_->setSnapStep(0.05);
    // The shipped-arena default: 4 m x 4 m, start at the centre, nothing else.
    QCOMPARE(editor_->arena().sizeX, 4.0);
    QVERIFY(editor_->arena().obstacles.empty());
    QVERIFY(editor_->arena().goals.empty());
  }
  void cleanup() { editor_.reset(); }

  void clickPlacesSnappedObstacle() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    click(0.52, -0.31);  // nearest 5 cm grid point: (0.50, -0.30)
    const recolab::Json j = json();
    QCOMPARE(j["obstacles"].size(), std::size_t{1});
    QVERIFY(std::abs(j["obstacles"][0]["x"].get<double>() - 0.50) < kTol);
    QVERIFY(std::abs(j["obstacles"][0]["y"].get<double>() + 0.30) < kTol);
    QVERIFY(std::abs(j["obstacles"][0]["size"][0].get<double>() - 0.2) < kTol);
    QVERIFY(std::abs(j["obstacles"][0]["size"][1].get<double>() - 0.2) < kTol);
    QCOMPARE(editor_->undoStack()->count(), 1);
  }

  void dragSpansObstacleCornerToCorner() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    drag(-1.01, 1.02, -0.39, 0.79);  // snapped corners (-1.0, 1.0) and (-0.4, 0.8)
    QCOMPARE(editor_->arena().obstacles.size(), std::size_t{1});
    const auto& o = editor_->arena().obstacles[0];
    QVERIFY(std::abs(o.x + 0.7) < kTol);
    QVERIFY(std::abs(o.y - 0.9) < kTol);
    QVERIFY(std::abs(o.sizeX - 0.6) < kTol);
    QVERIFY(std::abs(o.sizeY - 0.2) < kTol);
    QCOMPARE(editor_->undoStack()->count(), 1);  // one command for the whole drag
  }

  void moveObstacleByDragAndUndo() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    click(0.5, -0.3);
    const recolab::arena::Arena placed = editor_->arena();
    editor_->setTool(ArenaEditor::Tool::Select);
    drag(0.5, -0.3, 0.83, -0.09);  // by (+0.33, +0.21): lands on the grid point (0.85, -0.10)
    QCOMPARE(editor_->arena().obstacles.size(), std::size_t{1});
    QVERIFY(std::abs(editor_->arena().obstacles[0].x - 0.85) < kTol);
    QVERIFY(std::abs(editor_->arena().obstacles[0].y + 0.10) < kTol);
    QCOMPARE(editor_->selection().kind, ArenaSelection::Kind::Obstacle);
    editor_->undoStack()->undo();
    QVERIFY(editor_->arena() == placed);
    QCOMPARE(json(), recolab::arena::toJson(placed));
    editor_->undoStack()->redo();
    QVERIFY(std::abs(editor_->arena().obstacles[0].x - 0.85) < kTol);
  }

  void resizeByCornerDragKeepsOppositeCorner() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    click(0.0, 0.5);  // 0.2 x 0.2 box centred (0, 0.5): corners at x ±0.1, y 0.4..0.6
    editor_->setTool(ArenaEditor::Tool::Select);
    click(0.0, 0.5);  // select it (a click without motion changes nothing)
    QCOMPARE(editor_->undoStack()->count(), 1);
    drag(0.1, 0.6, 0.41, 0.79);  // top-right corner to (0.4, 0.8); bottom-left (-0.1, 0.4) stays
    const auto& o = editor_->arena().obstacles.at(0);
    QVERIFY(std::abs(o.sizeX - 0.5) < kTol);
    QVERIFY(std::abs(o.sizeY - 0.4) < kTol);
    QVERIFY(std::abs(o.x - 0.15) < 1e-9);
    QVERIFY(std::abs(o.y - 0.6) < 1e-9);
  }

  void rotateResizeDeleteSelected() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    click(-1.0, -1.0);
    editor_->setTool(ArenaEditor::Tool::Select);
    click(-1.0, -1.0);
    editor_->rotateSelected(30.0);
    QVERIFY(std::abs(json()["obstacles"][0]["yaw"].get<double>() - 30.0) < 1e-9);  // degrees in the file
    editor_->resizeSelected(0.6, 0.1);
    QVERIFY(std::abs(editor_->arena().obstacles[0].sizeX - 0.6) < kTol);
    QTest::keyClick(editor_->view(), Qt::Key_Delete);
    QVERIFY(editor_->arena().obstacles.empty());
    editor_->undoStack()->undo();
    QCOMPARE(editor_->arena().obstacles.size(), std::size_t{1});
  }

  void placeGoalsStartAndLight() {
    editor_->setTool(ArenaEditor::Tool::Goal);
    click(-1.48, 1.52);  // the thesis's goal A (-1.5, 1.5)
    click(1.41, -1.38);  // goal B (1.4, -1.4)
    const recolab::Json j = json();
    QCOMPARE(j["goals"].size(), std::size_t{2});
    QCOMPARE(j["goals"][0]["name"].get<std::string>(), std::string("A"));
    QCOMPARE(j["goals"][1]["name"].get<std::string>(), std::string("B"));
    QVERIFY(std::abs(j["goals"][0]["x"].get<double>() + 1.5) < kTol);
    QVERIFY(std::abs(j["goals"][0]["y"].get<double>() - 1.5) < kTol);
    QVERIFY(std::abs(j["goals"][1]["x"].get<double>() - 1.4) < kTol);
    editor_->setTool(ArenaEditor::Tool::Start);
    click(0.26, 0.24);
    QVERIFY(std::abs(json()["start"]["x"].get<double>() - 0.25) < kTol);
    QVERIFY(std::abs(json()["start"]["y"].get<double>() - 0.25) < kTol);
    editor_->setTool(ArenaEditor::Tool::Light);
    click(1.0, 1.0);
    QCOMPARE(json()["lights"].size(), std::size_t{1});
    // Undo all four edits, one at a time, back to the empty arena.
    for (int k = 0; k < 4; ++k) editor_->undoStack()->undo();
    QVERIFY(editor_->arena() == recolab::arena::Arena{});
  }

  void goalOutsideArenaIsRefused() {
    editor_->setTool(ArenaEditor::Tool::Goal);
    click(2.1, 0.0);  // past the east wall (arena spans ±2 m)
    QVERIFY(editor_->arena().goals.empty());
    QCOMPARE(editor_->undoStack()->count(), 0);
  }

  void livePathAndUnreachableGoal() {
    editor_->setTool(ArenaEditor::Tool::Goal);
    click(-1.5, 1.5);
    QVERIFY(waitForPaths());
    QCOMPARE(editor_->paths().size(), std::size_t{1});
    const auto& open = editor_->paths()[0];
    QVERIFY(open.reachable);
    // No obstacles: the 8-connected path is at least the straight line and at most the straight line with
    // one 45° turn detour (octile distance), plus a cell of slack for the exact end points.
    const double straight = std::hypot(1.5, 1.5);
    QVERIFY(open.length >= straight - 0.05);
    QVERIFY(open.length <= straight + 0.1);
    QVERIFY(open.points.size() >= 2);
    qInfo("A* preview on the worker: %.2f ms", editor_->lastPlanMilliseconds());

    // A wall across the arena from edge to edge cuts the goal off.
    recolab::arena::Arena walled = editor_->arena();
    recolab::arena::Obstacle wall;
    wall.x = 0.0;
    wall.y = 1.0;
    wall.sizeX = 4.0;
    wall.sizeY = 0.1;
    walled.obstacles.push_back(wall);
    editor_->applyEdit(walled, QStringLiteral("wall"));
    QVERIFY(waitForPaths());
    QCOMPARE(editor_->paths().size(), std::size_t{1});
    QVERIFY(!editor_->paths()[0].reachable);
    editor_->undoStack()->undo();
    QVERIFY(waitForPaths());
    QVERIFY(editor_->paths()[0].reachable);
  }

  void dragKeepsGuiResponsive() {
    // Each simulated mouse event is handled (redraw + plan request) well within a frame budget; planning
    // itself runs on the worker. Reported, not asserted (no timing assertions in tests).
    editor_->setArena(recolab::arena::loadArena(RECOLAB_SOURCE_DIR "/arenas/thesis-obstacles.json"));
    QVERIFY(waitForPaths());
    editor_->setTool(ArenaEditor::Tool::Select);
    QElapsedTimer timer;
    qint64 worst = 0;
    QTest::mousePress(viewport(), Qt::LeftButton, {}, pixel(0.0, -0.8));
    for (int k = 1; k <= 20; ++k) {
      timer.start();
      QTest::mouseMove(viewport(), pixel(0.0, -0.8 + 0.02 * k));
      worst = std::max(worst, timer.elapsed());
    }
    QTest::mouseRelease(viewport(), Qt::LeftButton, {}, pixel(0.0, -0.4));
    qInfo("worst mouse-move handling during a drag: %lld ms; last A* plan %.2f ms",
          static_cast<long long>(worst), editor_->lastPlanMilliseconds());
    QVERIFY(waitForPaths());
    QVERIFY(std::abs(editor_->arena().obstacles[0].y + 0.4) < kTol);
    QCOMPARE(editor_->paths().size(), std::size_t{3});
  }

  void saveAndLoadRoundTrip() {
    editor_->setTool(ArenaEditor::Tool::Obstacle);
    click(0.5, 0.5);
    editor_->setTool(ArenaEditor::Tool::Goal);
    click(-1.0, -1.0);
    QTemporaryDir dir;
    const std::filesystem::path file = dir.filePath(QStringLiteral("edited.json")).toStdString();
    QVERIFY(editor_->saveFile(file));
    QVERIFY(recolab::arena::loadArena(file) == editor_->arena());
    const recolab::arena::Arena saved = editor_->arena();
    ArenaEditor other;
    QVERIFY(other.loadFile(file));
    QVERIFY(other.arena() == saved);
    QVERIFY(!other.loadFile(dir.filePath(QStringLiteral("missing.json")).toStdString()));
  }
};

}  // namespace

QTEST_MAIN(ArenaEditorTest)
#include "arena_editor_test.moc"
