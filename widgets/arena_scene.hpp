// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Draws an arena (top view) into a QGraphicsScene: metric grid, walls, obstacles, start pose, goals, lights
// and the planned A* paths. Pure rendering: the scene is rebuilt from the value on every change, which is
// cheap for arenas of a few dozen items and keeps the scene a function of (arena, selection, paths).

#include <QGraphicsScene>
#include <QPointF>
#include <QString>
#include <string>
#include <vector>

#include "recolab/arena/arena.hpp"

namespace recolab::widgets {

/// What is selected in the arena editor.
struct ArenaSelection {
  enum class Kind { None, Obstacle, Goal, Start, Light };
  Kind kind = Kind::None;
  int index = -1;  ///< into the arena's obstacles/goals/lights (0 for the start)
  bool operator==(const ArenaSelection&) const = default;
};

/// The A* path from the start to one goal, in metres (arena coordinates).
struct GoalPath {
  std::string goal;
  bool reachable = false;
  std::vector<QPointF> points;  ///< start … goal (empty if unreachable)
  double length = 0.0;          ///< m
  QString reason;               ///< why unreachable ("goal inside an obstacle", "no path", …)
};

/// Scene coordinates are metres with y pointing down: scene = (x, −y). These convert.
inline QPointF toScene(double x, double y) {
  return {x, -y};
}
inline QPointF fromScene(const QPointF& p) {
  return {p.x(), -p.y()};
}

/// The four corners of an obstacle (after yaw), arena coordinates, counter-clockwise.
std::vector<QPointF> obstacleCorners(const arena::Obstacle& o);

class ArenaScene : public QGraphicsScene {
  Q_OBJECT
 public:
  explicit ArenaScene(QObject* parent = nullptr);

  /// Redraws everything. `gridStep` (m) is the minor grid spacing (0: no grid).
  void render(const arena::Arena& arena, const ArenaSelection& selection, const std::vector<GoalPath>& paths,
              double gridStep);

  /// Scene rectangle that shows the whole arena with its walls and a margin.
  static QRectF arenaRect(const arena::Arena& arena);
};

}  // namespace recolab::widgets
