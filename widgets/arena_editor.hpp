// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The arena editor: a metric top view (QGraphicsView) with tools to add, move, resize, rotate and delete box
// obstacles and to place the start pose, named goals and lights by clicking; positions snap to the grid.
// Every change is one undoable command holding the arena before and after. The A* path from the start to
// each goal is replanned on a worker after every change and drawn live; unreachable goals are flagged.

#include <QUndoStack>
#include <QWidget>
#include <filesystem>
#include <vector>

#include "arena_scene.hpp"
#include "recolab/arena/arena.hpp"

class QDoubleSpinBox;
class QGraphicsView;
class QLabel;
class QLineEdit;
class QActionGroup;
class QStackedWidget;

namespace recolab::widgets {

class PathPlanner;

class ArenaEditor : public QWidget {
  Q_OBJECT
 public:
  enum class Tool { Select, Obstacle, Start, Goal, Light };

  explicit ArenaEditor(QWidget* parent = nullptr);
  ~ArenaEditor() override;

  /// Replaces the arena being edited (clears the undo history).
  void setArena(const arena::Arena& arena);
  const arena::Arena& arena() const { return arena_; }

  /// Loads/saves an arena file (SPEC §7 schema). Errors are shown to the user and returned as false.
  bool loadFile(const std::filesystem::path& file);
  bool saveFile(const std::filesystem::path& file);

  void setTool(Tool tool);
  Tool tool() const { return tool_; }
  /// Grid and snapping step, m (0 = no snapping).
  void setSnapStep(double metres);
  double snapStep() const { return snap_; }
  /// Robot radius used to inflate obstacles for the path preview, m.
  void setRobotRadius(double metres);

  const ArenaSelection& selection() const { return selection_; }
  void select(const ArenaSelection& selection);
  /// Edits of the selected obstacle (undoable).
  void rotateSelected(double degrees);
  void resizeSelected(double sizeX, double sizeY);
  void deleteSelected();
  /// Sets the arena's floor size (m), undoable.
  void setArenaSize(double sizeX, double sizeY);

  QGraphicsView* view() const { return view_; }
  QUndoStack* undoStack() { return &undo_; }
  /// Latest planned paths (for the arena shown, once `pathsReady` fired).
  const std::vector<GoalPath>& paths() const { return paths_; }
  bool planning() const;
  /// Worker time of the latest plan, ms.
  double lastPlanMilliseconds() const { return planMs_; }

  /// Applies a whole-arena edit as one undoable command named `text` (what every tool ends in).
  void applyEdit(const arena::Arena& after, const QString& text);

 signals:
  void arenaChanged(const recolab::arena::Arena& arena);
  void pathsReady();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  class Command;
  friend class Command;
  enum class Drag { None, Move, Resize, Create };

  void buildToolbar();
  void buildSidePanel();
  void setArenaFromCommand(const arena::Arena& arena);  // undo/redo entry point
  void clampSelection();
  void refresh();  // redraw from shown() and update the side panel
  void requestPaths();
  void fitView();
  void updateSidePanel();
  void updatePathReport();
  const arena::Arena& shown() const { return dragging_ ? preview_ : arena_; }

  // Mouse handling in metres.
  void press(const QPointF& m);
  void move(const QPointF& m);
  void release(const QPointF& m);
  ArenaSelection hitTest(const QPointF& m) const;
  int hitCorner(const QPointF& m) const;  // corner of the selected obstacle under m, or -1
  double pickTolerance() const;           // m per a few pixels at the current zoom
  double snapped(double v) const;
  QPointF snapped(const QPointF& m) const { return {snapped(m.x()), snapped(m.y())}; }
  QString nextGoalName() const;

  arena::Arena arena_;
  arena::Arena preview_;  // the arena while a drag is in progress
  bool dragging_ = false;
  Drag drag_ = Drag::None;
  QPointF dragStart_;  // m, snapped
  QPointF itemStart_;  // m: the dragged item's position at press
  int dragCorner_ = -1;
  ArenaSelection selection_;
  Tool tool_ = Tool::Select;
  double snap_ = 0.05;
  double robotRadius_ = 0.1;
  std::vector<GoalPath> paths_;
  double planMs_ = 0;

  QUndoStack undo_;
  ArenaScene* scene_ = nullptr;
  QGraphicsView* view_ = nullptr;
  PathPlanner* planner_ = nullptr;
  QActionGroup* tools_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* pathReport_ = nullptr;
  QDoubleSpinBox* sizeX_ = nullptr;
  QDoubleSpinBox* sizeY_ = nullptr;
  QDoubleSpinBox* snapBox_ = nullptr;
  QStackedWidget* itemPanel_ = nullptr;
  QDoubleSpinBox* obX_ = nullptr;
  QDoubleSpinBox* obY_ = nullptr;
  QDoubleSpinBox* obSizeX_ = nullptr;
  QDoubleSpinBox* obSizeY_ = nullptr;
  QDoubleSpinBox* obYaw_ = nullptr;
  QLineEdit* goalName_ = nullptr;
  QDoubleSpinBox* goalRadius_ = nullptr;
  QDoubleSpinBox* startYaw_ = nullptr;
  bool updatingPanel_ = false;
};

}  // namespace recolab::widgets
