// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The arena editor: a metric top view (QGraphicsView) with tools to add, move, resize, rotate and delete box
// obstacles and to place the start pose, named goals and lights by clicking; positions snap to the grid.
// Every change is one undoable command holding the arena before and after. The A* path from the start to
// each goal is replanned on a worker after every change and drawn live; unreachable goals are flagged. The
// selected goal, start or light has position fields; the view shows the cursor's position (m) and zooms
// with the wheel. Nothing around the view changes size while editing (fixed toolbar labels, a fixed-height
// message line), so the view never moves or re-fits under the mouse.

#include <QUndoStack>
#include <QWidget>
#include <filesystem>
#include <numbers>
#include <vector>

#include "arena_scene.hpp"
#include "recolab/arena/arena.hpp"

class QDoubleSpinBox;
class QGraphicsView;
class QLabel;
class QLineEdit;
class QAction;
class QActionGroup;
class QStackedWidget;
class QToolBar;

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
  /// True when the arena was edited since it was set, loaded or saved (undo back to that point: false).
  bool isModified() const { return !undo_.isClean(); }
  /// Takes the arena as it is now as saved (e.g. saved inside its experiment).
  void markSaved() { undo_.setClean(); }
  /// The message line below the view (errors such as an edit not applied), and the cursor's position.
  QString statusText() const { return statusFull_; }
  QLabel* cursorLabel() const { return cursor_; }
  QToolBar* toolBar() const { return toolBar_; }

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
  /// The arena became modified or unmodified (see isModified).
  void modifiedChanged(bool modified);
  /// An arena file was saved from the editor's toolbar (or saveFile).
  void fileSaved(const QString& file);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  class Command;
  friend class Command;
  enum class Drag { None, Move, Resize, Create };
  // Shared by arena_editor.cpp and arena_editor_panels.cpp.
  static constexpr double kMinObstacleSize = 0.02;  // m, when snapping is off
  static constexpr double kDegPerRad = 180.0 / std::numbers::pi;

  void buildToolbar();
  QWidget* buildSidePanel();                            // the side panel (in a scroll area)
  void setArenaFromCommand(const arena::Arena& arena);  // undo/redo entry point
  void clampSelection();
  void refresh();  // redraw from shown() and update the side panel
  void requestPaths();
  void fitView();
  void updateSidePanel();
  void updatePathReport();
  void setStatus(const QString& text);
  void showCursor(const QPointF& metres);
  /// Unsaved edits before another arena is opened: Save / Discard / Cancel; true to go on.
  bool confirmReplace();
  bool saveAs();
  /// The selected goal, start or light moved to the values typed in its fields (one undoable edit).
  void itemFieldsEdited();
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
  double fitScale_ = 0;  // view scale (px per scene unit) when the whole arena is fitted

  QUndoStack undo_;
  ArenaScene* scene_ = nullptr;
  QGraphicsView* view_ = nullptr;
  PathPlanner* planner_ = nullptr;
  QActionGroup* tools_ = nullptr;
  QToolBar* toolBar_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QLabel* status_ = nullptr;
  QString statusFull_;  // status_ shows it elided to its fixed height
  QLabel* cursor_ = nullptr;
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
  QDoubleSpinBox* goalX_ = nullptr;
  QDoubleSpinBox* goalY_ = nullptr;
  QDoubleSpinBox* startX_ = nullptr;
  QDoubleSpinBox* startY_ = nullptr;
  QDoubleSpinBox* startYaw_ = nullptr;
  QDoubleSpinBox* lightX_ = nullptr;
  QDoubleSpinBox* lightY_ = nullptr;
  QDoubleSpinBox* lightZ_ = nullptr;
  QDoubleSpinBox* lightIntensity_ = nullptr;
  bool updatingPanel_ = false;
};

}  // namespace recolab::widgets
