// SPDX-License-Identifier: GPL-3.0-or-later
#include "path_planner.hpp"

#include <QElapsedTimer>
#include <QMetaObject>

#include "recolab/planning/astar.hpp"
#include "recolab/planning/grid.hpp"

namespace recolab::widgets {

std::vector<GoalPath> planGoalPaths(const arena::Arena& arena, double robotRadius, double cellSize) {
  std::vector<GoalPath> out;
  if (arena.goals.empty()) return out;
  // One grid and one planner for all goals: the grid is the expensive part.
  std::optional<planning::OccupancyGrid> grid;
  QString gridError;
  try {
    grid = planning::OccupancyGrid::fromArena(arena, cellSize, robotRadius);
  } catch (const Error& e) {
    gridError = QString::fromStdString(e.what());
  }
  std::optional<planning::PathPlanner> planner;
  if (grid) planner.emplace(*grid);
  const planning::Point2 start{arena.start().x, arena.start().y};
  for (const arena::Goal& g : arena.goals) {
    GoalPath path;
    path.goal = g.name;
    const planning::Point2 goal{g.x, g.y};
    if (!planner) {
      path.reason = gridError;
    } else {
      const planning::Cell from = grid->cellAt(start.x, start.y), to = grid->cellAt(goal.x, goal.y);
      if (!grid->contains(from) || !grid->contains(to)) {
        path.reason = QStringLiteral("outside the arena");
      } else {
        const planning::PlanResult result = planner->plan(from, to);
        path.reachable = result.found;
        path.reason = QString::fromStdString(result.reason);
        if (result.found) {
          for (const planning::Point2& p : planning::routeOf(result, start, goal))
            path.points.emplace_back(p.x, p.y);
          path.length = result.length;
        }
      }
    }
    out.push_back(std::move(path));
  }
  return out;
}

PathPlanner::PathPlanner(QObject* parent) : QObject(parent) {
  worker_ = new QObject;  // owned by the thread: deleted via deleteLater when the thread ends
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName(QStringLiteral("path-planner"));
  thread_.start();
}

PathPlanner::~PathPlanner() {
  thread_.quit();
  thread_.wait();
}

void PathPlanner::request(const arena::Arena& arena, double robotRadius, double cellSize) {
  Job job{arena, robotRadius, cellSize};
  if (running_) {
    pending_ = std::move(job);
    return;
  }
  launch(std::move(job));
}

void PathPlanner::launch(Job job) {
  running_ = true;
  // The functor runs in the worker thread; its result is posted back to this object's (the GUI) thread.
  // `this` outlives the worker thread (the destructor joins it), so the post-back is safe.
  QMetaObject::invokeMethod(
      worker_,
      [this, job = std::move(job)] {
        QElapsedTimer timer;
        timer.start();
        std::vector<GoalPath> paths = planGoalPaths(job.arena, job.robotRadius, job.cellSize);
        const double ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
        QMetaObject::invokeMethod(
            this, [this, paths = std::move(paths), ms] { finished(paths, ms); }, Qt::QueuedConnection);
      },
      Qt::QueuedConnection);
}

void PathPlanner::finished(const std::vector<GoalPath>& paths, double milliseconds) {
  running_ = false;
  if (pending_) {
    Job next = std::move(*pending_);
    pending_.reset();
    launch(std::move(next));
    return;  // these paths are already stale
  }
  emit pathsReady(paths, milliseconds);
}

}  // namespace recolab::widgets
