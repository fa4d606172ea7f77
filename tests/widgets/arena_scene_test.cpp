// SPDX-License-Identifier: GPL-3.0-or-later
// The arena's top view (ArenaScene), item by item against the arena it draws: the scene rectangle is the
// walls plus the margin; scene y points down (toScene/fromScene are inverses); an obstacle's corners turn
// with its yaw (worked out by hand for 30° and 90°); every obstacle is drawn as its corners, the selected one
// with four handles; the grid has one line per step through the origin (none for step 0); a goal is a circle
// of its radius at (x, −y), labelled, and an unreachable one says so in red; a reachable path is drawn
// through its points; the start is an arrow along its yaw.

#include "arena_scene.hpp"

#include <QGraphicsEllipseItem>
#include <QGraphicsLineItem>
#include <QGraphicsPathItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QtTest>
#include <cmath>
#include <numbers>

#include "recolab/arena/arena.hpp"

using namespace recolab;
using recolab::widgets::ArenaScene;
using recolab::widgets::ArenaSelection;
using recolab::widgets::GoalPath;

namespace {

constexpr double kEps = 1e-9;

arena::Arena thesisArena() {
  return arena::loadArena(std::filesystem::path(RECOLAB_SOURCE_DIR) / "arenas/thesis-obstacles.json");
}

template <class Item>
QList<Item*> itemsOf(const ArenaScene& scene) {
  QList<Item*> out;
  for (QGraphicsItem* i : scene.items())
    if (auto* x = qgraphicsitem_cast<Item*>(i)) out << x;
  return out;
}

bool near(const QPointF& a, const QPointF& b) {
  return std::abs(a.x() - b.x()) < kEps && std::abs(a.y() - b.y()) < kEps;
}

}  // namespace

class ArenaSceneTest : public QObject {
  Q_OBJECT
 private slots:
  void sceneIsTheArenaWithItsWallsAndAMargin() {
    const arena::Arena a = thesisArena();  // 4 × 4 m, walls 5 cm thick
    const QRectF r = ArenaScene::arenaRect(a);
    QVERIFY(near(r.topLeft(), {-2.3, -2.3}));
    QVERIFY(near(r.bottomRight(), {2.3, 2.3}));
    ArenaScene scene;
    scene.render(a, {}, {}, 0.0);
    QCOMPARE(scene.sceneRect(), r);
    QVERIFY(near(widgets::toScene(1.5, -1.4), {1.5, 1.4}));
    QVERIFY(near(widgets::fromScene(widgets::toScene(-0.3, 0.7)), {-0.3, 0.7}));
  }

  void obstacleCornersTurnWithTheYaw() {
    arena::Obstacle o;
    o.x = 1.0;
    o.y = 2.0;
    o.sizeX = 0.4;
    o.sizeY = 0.2;
    o.yaw = std::numbers::pi / 2;  // the long side along y
    const auto c = widgets::obstacleCorners(o);
    QCOMPARE(c.size(), std::size_t{4});
    QVERIFY(near(c[0], {1.1, 1.8}));  // (−0.2, −0.1) turned by 90°: (0.1, −0.2)
    QVERIFY(near(c[1], {1.1, 2.2}));
    QVERIFY(near(c[2], {0.9, 2.2}));
    QVERIFY(near(c[3], {0.9, 1.8}));
    o.yaw = std::numbers::pi / 6;  // 30°: (0.2, 0.1) → (0.2 cos − 0.1 sin, 0.2 sin + 0.1 cos)
    const QPointF third = widgets::obstacleCorners(o)[2];
    QVERIFY(near(third, {1.0 + 0.2 * std::sqrt(3.0) / 2 - 0.05, 2.0 + 0.1 + 0.1 * std::sqrt(3.0) / 2}));
  }

  void everyObstacleIsDrawnAndTheSelectedOneHasHandles() {
    const arena::Arena a = thesisArena();
    ArenaScene scene;
    scene.render(a, {}, {}, 0.0);
    // The obstacles and the start arrow are the polygons.
    QCOMPARE(itemsOf<QGraphicsPolygonItem>(scene).size(), static_cast<qsizetype>(a.obstacles.size() + 1));
    bool wideWall = false;  // the 1.6 m wall in front of C, drawn at y = +0.8 in the scene
    for (auto* p : itemsOf<QGraphicsPolygonItem>(scene)) {
      const QRectF b = p->polygon().boundingRect();
      if (std::abs(b.width() - 1.6) < kEps && std::abs(b.center().y() - 0.8) < kEps) wideWall = true;
    }
    QVERIFY(wideWall);
    const qsizetype rectsBefore = itemsOf<QGraphicsRectItem>(scene).size();
    scene.render(a, {ArenaSelection::Kind::Obstacle, 1}, {}, 0.0);
    QCOMPARE(itemsOf<QGraphicsRectItem>(scene).size(), rectsBefore + 4);
  }

  void gridLinesRunThroughTheOriginAtTheStep() {
    const arena::Arena a = thesisArena();
    ArenaScene scene;
    scene.render(a, {}, {}, 0.5);
    // x = −2, −1.5, …, 2 and the same in y: 9 + 9 lines.
    const auto lines = itemsOf<QGraphicsLineItem>(scene);
    QCOMPARE(lines.size(), 18);
    bool throughOrigin = false;
    for (auto* l : lines) throughOrigin |= std::abs(l->line().x1()) < kEps && std::abs(l->line().x2()) < kEps;
    QVERIFY(throughOrigin);
    scene.render(a, {}, {}, 0.0);
    QCOMPARE(itemsOf<QGraphicsLineItem>(scene).size(), 0);
  }

  void goalsArePlacedAndUnreachableOnesSaySo() {
    const arena::Arena a = thesisArena();
    GoalPath toB{"B", true, {QPointF(0, 0), QPointF(1.2, -0.3), QPointF(1.4, -1.4)}, 2.6, {}};
    GoalPath toC{"C", false, {}, 0.0, QStringLiteral("no path")};
    ArenaScene scene;
    scene.render(a, {}, {toB, toC}, 0.0);
    // Goals and the light are the circles; C, at (0, −1.4) with radius 0.1, is at (0, 1.4) in the scene.
    const auto circles = itemsOf<QGraphicsEllipseItem>(scene);
    QCOMPARE(circles.size(), static_cast<qsizetype>(a.goals.size() + a.lights.size()));
    bool cDrawn = false;
    for (auto* e : circles)
      if (near(e->rect().center(), {0.0, 1.4}) && std::abs(e->rect().width() - 0.2) < kEps) {
        cDrawn = true;
        QCOMPARE(e->pen().color(), QColor(200, 40, 40));  // unreachable: red
      }
    QVERIFY(cDrawn);
    QStringList labels;
    for (auto* t : itemsOf<QGraphicsSimpleTextItem>(scene)) labels << t->text();
    QVERIFY2(labels.contains(QStringLiteral("C (unreachable)")), qPrintable(labels.join(", ")));
    QVERIFY(labels.contains(QStringLiteral("B")));
    QVERIFY(labels.contains(QStringLiteral("start")));
    // The one reachable path, through its three points (scene y flipped).
    const auto paths = itemsOf<QGraphicsPathItem>(scene);
    const QGraphicsPathItem* route = nullptr;
    for (auto* p : paths)
      if (p->path().elementCount() == 3) route = p;
    QVERIFY(route);
    QVERIFY(near(route->path().elementAt(1), {1.2, 0.3}));
    QVERIFY(near(route->path().elementAt(2), {1.4, 1.4}));
  }

  void theStartIsAnArrowAlongItsYaw() {
    arena::Arena a = thesisArena();
    a.starts.front() = arena::Pose2{0.5, -0.25, std::numbers::pi / 2};  // facing +y
    ArenaScene scene;
    scene.render(a, {}, {}, 0.0);
    const QGraphicsPolygonItem* arrow = nullptr;
    for (auto* p : itemsOf<QGraphicsPolygonItem>(scene))
      if (p->polygon().size() == 4 && near(p->polygon()[2], widgets::toScene(0.5, -0.25))) arrow = p;
    QVERIFY(arrow);
    // The tip 0.15 m ahead of the base, along +y in the arena, −y in the scene.
    QVERIFY(near(arrow->polygon()[0], widgets::toScene(0.5, -0.25 + 0.15)));
  }
};

QTEST_MAIN(ArenaSceneTest)
#include "arena_scene_test.moc"
