// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Plans the A* path from the arena's start to each goal on a worker thread, so editing never waits for the
// planner. Requests made while a plan is running are coalesced: only the newest arena is planned next.

#include <QObject>
#include <QThread>
#include <optional>
#include <vector>

#include "arena_scene.hpp"
#include "recolab/arena/arena.hpp"

namespace recolab::widgets {

/// Plans every goal of `arena` (synchronously): A* on the core's occupancy grid with cells of `cellSize` m,
/// obstacles and walls inflated by `robotRadius` m.
std::vector<GoalPath> planGoalPaths(const arena::Arena& arena, double robotRadius, double cellSize);

class PathPlanner : public QObject {
  Q_OBJECT
 public:
  explicit PathPlanner(QObject* parent = nullptr);
  ~PathPlanner() override;  ///< waits for a plan in progress (they take milliseconds)

  /// Plans `arena` on the worker (or after the plan in progress, replacing any older pending request).
  void request(const arena::Arena& arena, double robotRadius, double cellSize);
  /// True while a plan is running or pending.
  bool busy() const { return running_ || pending_.has_value(); }

 signals:
  /// The paths for the newest arena planned so far, and how long planning took on the worker (ms).
  void pathsReady(const std::vector<recolab::widgets::GoalPath>& paths, double milliseconds);

 private:
  struct Job {
    arena::Arena arena;
    double robotRadius = 0, cellSize = 0;
  };
  void launch(Job job);
  void finished(const std::vector<GoalPath>& paths, double milliseconds);

  QThread thread_;
  QObject* worker_ = nullptr;  // lives in thread_, deleted when it finishes
  bool running_ = false;
  std::optional<Job> pending_;
};

}  // namespace recolab::widgets
