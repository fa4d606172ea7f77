// SPDX-License-Identifier: GPL-3.0-or-later
#include "arena_scene.hpp"

#include <QBrush>
#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsPolygonItem>
#include <QGraphicsSimpleTextItem>
#include <QPainterPath>
#include <QPen>
#include <cmath>

namespace recolab::widgets {

namespace {

// Drawing sizes in metres (the scene is metric) and colours.
constexpr double kMargin = 0.25;            // m around the walls
constexpr double kMajorGridStep = 1.0;      // m between emphasised grid lines
constexpr double kStartArrowLength = 0.15;  // m
constexpr double kLightRadius = 0.05;       // m
constexpr double kSelectionPad = 0.03;      // m around the selected item's outline
const QColor kFloor(246, 244, 238);
const QColor kGridMinor(225, 222, 214);
const QColor kGridMajor(190, 186, 176);
const QColor kWall(90, 90, 100);
const QColor kObstacle(150, 120, 95);
const QColor kStart(30, 110, 200);
const QColor kGoal(30, 150, 70);
const QColor kUnreachable(200, 40, 40);
const QColor kLight(235, 190, 30);
const QColor kSelection(255, 120, 0);

// A cosmetic pen keeps its pixel width whatever the zoom.
QPen cosmetic(const QColor& colour, double width = 1.0, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(colour, width, style);
  pen.setCosmetic(true);
  return pen;
}

void addLabel(QGraphicsScene& scene, const QString& text, const QPointF& at, const QColor& colour) {
  auto* label = scene.addSimpleText(text);
  label->setBrush(colour);
  label->setFlag(QGraphicsItem::ItemIgnoresTransformations);  // constant pixel size text
  label->setPos(at);
  label->setZValue(10);
}

}  // namespace

std::vector<QPointF> obstacleCorners(const arena::Obstacle& o) {
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const double hx = o.sizeX / 2, hy = o.sizeY / 2;
  std::vector<QPointF> corners;
  for (const auto& [u, v] : {std::pair{-hx, -hy}, std::pair{hx, -hy}, std::pair{hx, hy}, std::pair{-hx, hy}})
    corners.emplace_back(o.x + c * u - s * v, o.y + s * u + c * v);
  return corners;
}

ArenaScene::ArenaScene(QObject* parent) : QGraphicsScene(parent) {}

QRectF ArenaScene::arenaRect(const arena::Arena& arena) {
  const double hx = arena.sizeX / 2 + arena.wallThickness + kMargin;
  const double hy = arena.sizeY / 2 + arena.wallThickness + kMargin;
  return {-hx, -hy, 2 * hx, 2 * hy};
}

void ArenaScene::render(const arena::Arena& arena, const ArenaSelection& selection,
                        const std::vector<GoalPath>& paths, double gridStep) {
  clear();
  setSceneRect(arenaRect(arena));
  const double hx = arena.sizeX / 2, hy = arena.sizeY / 2;

  // Floor and metric grid, lines through the origin so snapped positions sit on them.
  addRect(QRectF(-hx, -hy, arena.sizeX, arena.sizeY), Qt::NoPen, QBrush(kFloor))->setZValue(-3);
  if (gridStep > 0) {
    const int nx = static_cast<int>(std::floor(hx / gridStep + 1e-9));
    const int ny = static_cast<int>(std::floor(hy / gridStep + 1e-9));
    const int majorEvery = std::max(1, static_cast<int>(std::lround(kMajorGridStep / gridStep)));
    for (int i = -nx; i <= nx; ++i) {
      const double x = i * gridStep;
      addLine(x, -hy, x, hy, cosmetic(i % majorEvery == 0 ? kGridMajor : kGridMinor))->setZValue(-2);
    }
    for (int j = -ny; j <= ny; ++j) {
      const double y = j * gridStep;
      addLine(-hx, y, hx, y, cosmetic(j % majorEvery == 0 ? kGridMajor : kGridMinor))->setZValue(-2);
    }
  }

  // Walls stand just outside the arena's size.
  if (arena.wallHeight > 0) {
    const double t = arena.wallThickness;
    QPainterPath walls;
    walls.addRect(QRectF(-hx - t, -hy - t, arena.sizeX + 2 * t, arena.sizeY + 2 * t));
    walls.addRect(QRectF(-hx, -hy, arena.sizeX, arena.sizeY));
    addPath(walls, Qt::NoPen, QBrush(kWall))->setZValue(-1);
  }

  // Obstacles as rotated rectangles.
  for (std::size_t i = 0; i < arena.obstacles.size(); ++i) {
    QPolygonF poly;
    for (const QPointF& c : obstacleCorners(arena.obstacles[i])) poly << toScene(c.x(), c.y());
    const bool selected =
        selection.kind == ArenaSelection::Kind::Obstacle && selection.index == static_cast<int>(i);
    auto* item = addPolygon(poly, cosmetic(selected ? kSelection : kObstacle.darker(), selected ? 2.5 : 1.0),
                            QBrush(kObstacle));
    item->setZValue(1);
    if (selected) {
      for (const QPointF& c : poly)  // resize handles at the corners
        addRect(QRectF(c.x() - kSelectionPad, c.y() - kSelectionPad, 2 * kSelectionPad, 2 * kSelectionPad),
                cosmetic(kSelection), QBrush(Qt::white))
            ->setZValue(2);
    }
  }

  // Planned paths (under the markers).
  for (const GoalPath& path : paths) {
    if (!path.reachable || path.points.size() < 2) continue;
    QPainterPath line(toScene(path.points.front().x(), path.points.front().y()));
    for (std::size_t k = 1; k < path.points.size(); ++k)
      line.lineTo(toScene(path.points[k].x(), path.points[k].y()));
    addPath(line, cosmetic(kGoal, 2.0, Qt::DashLine))->setZValue(3);
  }

  // Goals, labelled; unreachable ones in red.
  for (std::size_t i = 0; i < arena.goals.size(); ++i) {
    const arena::Goal& g = arena.goals[i];
    bool unreachable = false;
    for (const GoalPath& p : paths)
      if (p.goal == g.name && !p.reachable) unreachable = true;
    const QColor colour = unreachable ? kUnreachable : kGoal;
    const bool selected =
        selection.kind == ArenaSelection::Kind::Goal && selection.index == static_cast<int>(i);
    const QPointF c = toScene(g.x, g.y);
    addEllipse(QRectF(c.x() - g.radius, c.y() - g.radius, 2 * g.radius, 2 * g.radius),
               cosmetic(selected ? kSelection : colour, selected ? 2.5 : 1.5), QBrush(colour.lighter(170)))
        ->setZValue(4);
    addLabel(*this,
             QString::fromStdString(g.name) + (unreachable ? QStringLiteral(" (unreachable)") : QString()),
             QPointF(c.x() + g.radius, c.y() - g.radius), colour);
  }

  // Lights.
  for (std::size_t i = 0; i < arena.lights.size(); ++i) {
    const arena::Light& l = arena.lights[i];
    const bool selected =
        selection.kind == ArenaSelection::Kind::Light && selection.index == static_cast<int>(i);
    const QPointF c = toScene(l.x, l.y);
    addEllipse(QRectF(c.x() - kLightRadius, c.y() - kLightRadius, 2 * kLightRadius, 2 * kLightRadius),
               cosmetic(selected ? kSelection : kLight.darker(), selected ? 2.5 : 1.0), QBrush(kLight))
        ->setZValue(4);
  }

  // Start pose: an arrow along its yaw.
  const arena::Pose2& s = arena.start();
  const QPointF base = toScene(s.x, s.y);
  const QPointF tip =
      toScene(s.x + kStartArrowLength * std::cos(s.yaw), s.y + kStartArrowLength * std::sin(s.yaw));
  const double wing = kStartArrowLength * 0.4;
  const QPointF left = toScene(s.x + wing * std::cos(s.yaw + 2.3), s.y + wing * std::sin(s.yaw + 2.3));
  const QPointF right = toScene(s.x + wing * std::cos(s.yaw - 2.3), s.y + wing * std::sin(s.yaw - 2.3));
  const bool startSelected = selection.kind == ArenaSelection::Kind::Start;
  addPolygon(QPolygonF{{tip, left, base, right}}, cosmetic(startSelected ? kSelection : kStart.darker(), 1.5),
             QBrush(kStart))
      ->setZValue(5);
  addLabel(*this, QStringLiteral("start"), base, kStart);
}

}  // namespace recolab::widgets
