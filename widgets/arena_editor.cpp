// SPDX-License-Identifier: GPL-3.0-or-later
// The arena editor: its layout (the view and the message line), the arena's edits as undoable commands, the
// arena files, drawing, and the mouse (picking, what a click or drag does with each tool, the wheel zoom).
// The toolbar and the side panel are in arena_editor_panels.cpp.
#include "arena_editor.hpp"

#include <QAction>
#include <QActionGroup>
#include <QGraphicsView>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QUndoCommand>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dialogs.hpp"
#include "file_paths.hpp"
#include "path_planner.hpp"

namespace recolab::widgets {

namespace {

constexpr double kDefaultObstacleSize = 0.2;    // m, a box placed by a plain click
constexpr double kDefaultObstacleHeight = 0.2;  // m
constexpr double kDefaultGoalRadius = 0.1;      // m (SPEC §5)
constexpr double kPickPixels = 8.0;             // how near (px) a click must be to pick a marker
constexpr double kPlanCellSize = 0.05;          // m, the fitness function's default A* grid
constexpr int kStatusLines = 2;                 // the message line's fixed height, in text lines
constexpr double kWheelZoomPerDegree = 1.0125;  // view scale per degree of wheel rotation
constexpr double kMaxZoom = 50.0;               // relative to the fitted view
constexpr double kMinZoom = 0.5;

// A point's coordinates in an obstacle's own frame (centre at 0, axes along its sides).
QPointF toLocal(const arena::Obstacle& o, const QPointF& m) {
  const double c = std::cos(o.yaw), s = std::sin(o.yaw);
  const double dx = m.x() - o.x, dy = m.y() - o.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace

// One edit: the arena before and after. The first redo() (on push) applies it.
class ArenaEditor::Command : public QUndoCommand {
 public:
  Command(ArenaEditor& editor, arena::Arena before, arena::Arena after, const QString& text)
      : QUndoCommand(text), editor_(editor), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { editor_.setArenaFromCommand(before_); }
  void redo() override { editor_.setArenaFromCommand(after_); }

 private:
  ArenaEditor& editor_;
  arena::Arena before_, after_;
};

ArenaEditor::ArenaEditor(QWidget* parent) : QWidget(parent) {
  scene_ = new ArenaScene(this);
  view_ = new QGraphicsView(scene_, this);
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  view_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  view_->setMouseTracking(true);
  view_->viewport()->installEventFilter(this);
  view_->installEventFilter(this);  // Delete key on the focused view, even when the window is not active
  view_->setMinimumSize(320, 320);

  planner_ = new PathPlanner(this);
  connect(planner_, &PathPlanner::pathsReady, this, [this](const std::vector<GoalPath>& paths, double ms) {
    paths_ = paths;
    planMs_ = ms;
    scene_->render(shown(), selection_, paths_, snap_);
    updatePathReport();
    emit pathsReady();
  });

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  buildToolbar();
  auto* body = new QHBoxLayout;
  body->addWidget(view_, 1);
  QWidget* side = buildSidePanel();
  layout->addLayout(body, 1);
  body->addWidget(side);
  // The message line has a fixed height (long messages are elided, whole in the tooltip): a message
  // appearing never resizes the view, which would re-fit it under the mouse.
  auto* messages = new QHBoxLayout;
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  status_->setFixedHeight(status_->fontMetrics().lineSpacing() * kStatusLines + 2);
  cursor_ = new QLabel(this);
  cursor_->setAlignment(Qt::AlignRight | Qt::AlignTop);
  cursor_->setFixedWidth(
      cursor_->fontMetrics().horizontalAdvance(QStringLiteral("x = −99.999 m, y = −99.999 m")) + 8);
  cursor_->setToolTip(tr("Position under the mouse (m); the wheel zooms, Fit shows the whole arena"));
  messages->addWidget(status_, 1);
  messages->addWidget(cursor_);
  layout->addLayout(messages);
  connect(&undo_, &QUndoStack::cleanChanged, this, [this](bool clean) { emit modifiedChanged(!clean); });

  setArena(arena::Arena{});
}

ArenaEditor::~ArenaEditor() = default;

// --- state changes ---------------------------------------------------------------------------------------

void ArenaEditor::setArena(const arena::Arena& arena) {
  undo_.clear();
  arena_ = arena;
  selection_ = {};
  dragging_ = false;
  paths_.clear();
  refresh();
  fitView();
  emit arenaChanged(arena_);
}

void ArenaEditor::applyEdit(const arena::Arena& after, const QString& text) {
  // The same checks as loading a file, so the editor can never produce an arena the core rejects.
  try {
    (void)arena::arenaFromJson(JsonCursor(arena::toJson(after), "arena"));
  } catch (const Error& e) {
    setStatus(tr("Not applied: %1").arg(QString::fromStdString(e.what())));
    clampSelection();
    refresh();
    return;
  }
  setStatus({});
  undo_.push(new Command(*this, arena_, after, text));
}

void ArenaEditor::setArenaFromCommand(const arena::Arena& arena) {
  const bool resized = arena.sizeX != arena_.sizeX || arena.sizeY != arena_.sizeY;
  arena_ = arena;
  clampSelection();
  refresh();
  if (resized) fitView();
  emit arenaChanged(arena_);
}

void ArenaEditor::clampSelection() {
  // Keep the selection only if it still points at something.
  const auto count = [&](ArenaSelection::Kind k) -> int {
    switch (k) {
      case ArenaSelection::Kind::Obstacle:
        return static_cast<int>(arena_.obstacles.size());
      case ArenaSelection::Kind::Goal:
        return static_cast<int>(arena_.goals.size());
      case ArenaSelection::Kind::Light:
        return static_cast<int>(arena_.lights.size());
      case ArenaSelection::Kind::Start:
        return 1;
      case ArenaSelection::Kind::None:
        return 0;
    }
    return 0;
  };
  if (selection_.index >= count(selection_.kind)) selection_ = {};
}

void ArenaEditor::select(const ArenaSelection& selection) {
  selection_ = selection;
  scene_->render(shown(), selection_, paths_, snap_);
  updateSidePanel();
}

void ArenaEditor::setTool(Tool tool) {
  tool_ = tool;
  for (QAction* a : tools_->actions()) a->setChecked(static_cast<Tool>(a->data().toInt()) == tool);
}

void ArenaEditor::setSnapStep(double metres) {
  snap_ = std::max(0.0, metres);
  refresh();
}

void ArenaEditor::setRobotRadius(double metres) {
  robotRadius_ = metres;
  requestPaths();
}

void ArenaEditor::rotateSelected(double degrees) {
  if (selection_.kind != ArenaSelection::Kind::Obstacle) return;
  arena::Arena after = arena_;
  arena::Obstacle& o = after.obstacles[static_cast<std::size_t>(selection_.index)];
  o.yaw = std::remainder(o.yaw + degrees / kDegPerRad, 2 * std::numbers::pi);
  applyEdit(after, tr("Rotate obstacle"));
}

void ArenaEditor::resizeSelected(double sizeX, double sizeY) {
  if (selection_.kind != ArenaSelection::Kind::Obstacle) return;
  arena::Arena after = arena_;
  arena::Obstacle& o = after.obstacles[static_cast<std::size_t>(selection_.index)];
  o.sizeX = sizeX;
  o.sizeY = sizeY;
  applyEdit(after, tr("Resize obstacle"));
}

void ArenaEditor::deleteSelected() {
  arena::Arena after = arena_;
  const auto i = static_cast<std::size_t>(selection_.index);
  switch (selection_.kind) {
    case ArenaSelection::Kind::Obstacle:
      after.obstacles.erase(after.obstacles.begin() + static_cast<long>(i));
      break;
    case ArenaSelection::Kind::Goal:
      after.goals.erase(after.goals.begin() + static_cast<long>(i));
      break;
    case ArenaSelection::Kind::Light:
      after.lights.erase(after.lights.begin() + static_cast<long>(i));
      break;
    case ArenaSelection::Kind::Start:  // the arena always has a start
    case ArenaSelection::Kind::None:
      return;
  }
  selection_ = {};
  applyEdit(after, tr("Delete"));
}

void ArenaEditor::setArenaSize(double sizeX, double sizeY) {
  arena::Arena after = arena_;
  after.sizeX = sizeX;
  after.sizeY = sizeY;
  if (after != arena_) applyEdit(after, tr("Resize arena"));
}

bool ArenaEditor::loadFile(const std::filesystem::path& file) {
  try {
    setArena(arena::loadArena(file));
    setStatus(tr("Loaded %1").arg(QString::fromStdString(file.string())));
    return true;
  } catch (const Error& e) {
    setStatus(tr("Cannot load: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
}

bool ArenaEditor::saveFile(const std::filesystem::path& file) {
  try {
    arena::saveArena(file, arena_);
    undo_.setClean();
    setStatus(tr("Saved %1").arg(QString::fromStdString(file.string())));
    emit fileSaved(QString::fromStdString(file.string()));
    return true;
  } catch (const Error& e) {
    setStatus(tr("Cannot save: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
}

bool ArenaEditor::saveAs() {
  const QString f =
      askSaveFileName(this, tr("Save arena"), {}, tr("Arena (*.json)"), QStringLiteral(".json"));
  return !f.isEmpty() && saveFile(toPath(f));
}

bool ArenaEditor::confirmReplace() {
  if (!isModified()) return true;
  switch (askSaveChanges(this, tr("Unsaved arena"),
                         tr("The arena has unsaved edits. Save them before opening another arena?"))) {
    case QMessageBox::Save:
      return saveAs();
    case QMessageBox::Discard:
      return true;
    default:
      return false;
  }
}

void ArenaEditor::setStatus(const QString& text) {
  statusFull_ = text;
  status_->setToolTip(text);
  // Elided to about the lines the label holds, so it never needs more height.
  const int width =
      std::max(status_->width(), 100) * kStatusLines - status_->fontMetrics().averageCharWidth() * 8;
  status_->setText(status_->fontMetrics().elidedText(text, Qt::ElideRight, width));
}

void ArenaEditor::showCursor(const QPointF& m) {
  cursor_->setText(tr("x = %1 m, y = %2 m").arg(m.x(), 0, 'f', 3).arg(m.y(), 0, 'f', 3));
}

bool ArenaEditor::planning() const {
  return planner_->busy();
}

// --- drawing ---------------------------------------------------------------------------------------------

void ArenaEditor::refresh() {
  scene_->render(shown(), selection_, paths_, snap_);
  updateSidePanel();
  requestPaths();
}

void ArenaEditor::requestPaths() {
  planner_->request(shown(), robotRadius_, kPlanCellSize);
}

void ArenaEditor::fitView() {
  view_->fitInView(ArenaScene::arenaRect(arena_), Qt::KeepAspectRatio);
  fitScale_ = std::abs(view_->transform().m11());
}

void ArenaEditor::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (!dragging_) fitView();  // never re-fit under a drag: the item would land off the pointer
}

void ArenaEditor::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  fitView();
}

// --- mouse -----------------------------------------------------------------------------------------------

double ArenaEditor::pickTolerance() const {
  const double scale = std::abs(view_->transform().m11());
  return scale > 0 ? kPickPixels / scale : 0.05;
}

double ArenaEditor::snapped(double v) const {
  return snap_ > 0 ? std::round(v / snap_) * snap_ : v;
}

ArenaSelection ArenaEditor::hitTest(const QPointF& m) const {
  const arena::Arena& a = arena_;
  const double tol = pickTolerance();
  const auto near = [&](double x, double y, double r) { return std::hypot(m.x() - x, m.y() - y) <= r + tol; };
  if (near(a.start().x, a.start().y, 0.0)) return {ArenaSelection::Kind::Start, 0};
  for (int i = static_cast<int>(a.goals.size()) - 1; i >= 0; --i)
    if (near(a.goals[static_cast<std::size_t>(i)].x, a.goals[static_cast<std::size_t>(i)].y,
             a.goals[static_cast<std::size_t>(i)].radius))
      return {ArenaSelection::Kind::Goal, i};
  for (int i = static_cast<int>(a.lights.size()) - 1; i >= 0; --i)
    if (near(a.lights[static_cast<std::size_t>(i)].x, a.lights[static_cast<std::size_t>(i)].y, 0.0))
      return {ArenaSelection::Kind::Light, i};
  for (int i = static_cast<int>(a.obstacles.size()) - 1; i >= 0; --i)
    if (arena::insideObstacle(a.obstacles[static_cast<std::size_t>(i)], m.x(), m.y()))
      return {ArenaSelection::Kind::Obstacle, i};
  return {};
}

int ArenaEditor::hitCorner(const QPointF& m) const {
  if (selection_.kind != ArenaSelection::Kind::Obstacle) return -1;
  const auto corners = obstacleCorners(arena_.obstacles[static_cast<std::size_t>(selection_.index)]);
  for (int k = 0; k < 4; ++k)
    if (std::hypot(m.x() - corners[static_cast<std::size_t>(k)].x(),
                   m.y() - corners[static_cast<std::size_t>(k)].y()) <= pickTolerance())
      return k;
  return -1;
}

QString ArenaEditor::nextGoalName() const {
  for (char c = 'A'; c <= 'Z'; ++c)
    if (!arena_.findGoal(std::string(1, c))) return QString(QChar(c));
  return QStringLiteral("G%1").arg(arena_.goals.size() + 1);
}

bool ArenaEditor::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_ && event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if (key == Qt::Key_Delete || key == Qt::Key_Backspace) {
      deleteSelected();
      return true;
    }
    return false;
  }
  if (watched != view_->viewport()) return QWidget::eventFilter(watched, event);
  const auto metres = [this](QEvent* e) {
    return fromScene(view_->mapToScene(static_cast<QMouseEvent*>(e)->position().toPoint()));
  };
  switch (event->type()) {
    case QEvent::MouseButtonPress:
      if (static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton) return false;
      view_->setFocus();
      press(metres(event));
      return true;
    case QEvent::MouseMove:
      showCursor(metres(event));
      if (!dragging_) return false;
      move(metres(event));
      return true;
    case QEvent::Wheel: {
      // Zoom about the point under the mouse, between half and kMaxZoom times the fitted scale.
      auto* wheel = static_cast<QWheelEvent*>(event);
      const double degrees = wheel->angleDelta().y() / 8.0;
      if (degrees == 0) return false;
      const double scale = std::abs(view_->transform().m11());
      const double target = std::clamp(scale * std::pow(kWheelZoomPerDegree, degrees), fitScale_ * kMinZoom,
                                       fitScale_ * kMaxZoom);
      if (scale <= 0 || fitScale_ <= 0) return true;
      view_->setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
      view_->scale(target / scale, target / scale);
      return true;
    }
    case QEvent::MouseButtonRelease:
      if (static_cast<QMouseEvent*>(event)->button() != Qt::LeftButton || !dragging_) return false;
      release(metres(event));
      return true;
    default:
      return false;
  }
}

void ArenaEditor::press(const QPointF& m) {
  const QPointF s = snapped(m);
  arena::Arena after = arena_;
  switch (tool_) {
    case Tool::Obstacle:
      drag_ = Drag::Create;
      dragStart_ = s;
      dragging_ = true;
      move(m);
      return;
    case Tool::Start:
      after.starts.front().x = s.x();
      after.starts.front().y = s.y();
      selection_ = {ArenaSelection::Kind::Start, 0};
      applyEdit(after, tr("Place start"));
      return;
    case Tool::Goal:
      after.goals.push_back(arena::Goal{nextGoalName().toStdString(), s.x(), s.y(), kDefaultGoalRadius});
      selection_ = {ArenaSelection::Kind::Goal, static_cast<int>(after.goals.size()) - 1};
      applyEdit(after, tr("Add goal"));
      return;
    case Tool::Light: {
      arena::Light light;
      light.x = s.x();
      light.y = s.y();
      after.lights.push_back(light);
      selection_ = {ArenaSelection::Kind::Light, static_cast<int>(after.lights.size()) - 1};
      applyEdit(after, tr("Add light"));
      return;
    }
    case Tool::Select:
      break;
  }
  dragCorner_ = hitCorner(m);
  if (dragCorner_ >= 0) {
    drag_ = Drag::Resize;
  } else {
    select(hitTest(m));
    if (selection_.kind == ArenaSelection::Kind::None) return;
    drag_ = Drag::Move;
    const auto i = static_cast<std::size_t>(selection_.index);
    switch (selection_.kind) {
      case ArenaSelection::Kind::Obstacle:
        itemStart_ = {arena_.obstacles[i].x, arena_.obstacles[i].y};
        break;
      case ArenaSelection::Kind::Goal:
        itemStart_ = {arena_.goals[i].x, arena_.goals[i].y};
        break;
      case ArenaSelection::Kind::Light:
        itemStart_ = {arena_.lights[i].x, arena_.lights[i].y};
        break;
      case ArenaSelection::Kind::Start:
        itemStart_ = {arena_.start().x, arena_.start().y};
        break;
      case ArenaSelection::Kind::None:
        break;
    }
  }
  dragStart_ = m;
  preview_ = arena_;
  dragging_ = true;
}

void ArenaEditor::move(const QPointF& m) {
  preview_ = arena_;
  const auto i = static_cast<std::size_t>(selection_.index);
  switch (drag_) {
    case Drag::Create: {
      // A click gives a default box centred on the snapped point; a drag spans the box corner to corner.
      const QPointF end = snapped(m);
      const double minSize = snap_ > 0 ? snap_ : kMinObstacleSize;
      arena::Obstacle o;
      o.sizeZ = kDefaultObstacleHeight;
      const double w = std::abs(end.x() - dragStart_.x()), h = std::abs(end.y() - dragStart_.y());
      if (w < minSize && h < minSize) {
        o.x = dragStart_.x();
        o.y = dragStart_.y();
        o.sizeX = o.sizeY = kDefaultObstacleSize;
      } else {
        o.sizeX = std::max(w, minSize);
        o.sizeY = std::max(h, minSize);
        o.x = (end.x() + dragStart_.x()) / 2;
        o.y = (end.y() + dragStart_.y()) / 2;
      }
      preview_.obstacles.push_back(o);
      selection_ = {ArenaSelection::Kind::Obstacle, static_cast<int>(preview_.obstacles.size()) - 1};
      break;
    }
    case Drag::Move: {
      const QPointF to = snapped(itemStart_ + (m - dragStart_));
      switch (selection_.kind) {
        case ArenaSelection::Kind::Obstacle:
          preview_.obstacles[i].x = to.x(), preview_.obstacles[i].y = to.y();
          break;
        case ArenaSelection::Kind::Goal:
          preview_.goals[i].x = to.x(), preview_.goals[i].y = to.y();
          break;
        case ArenaSelection::Kind::Light:
          preview_.lights[i].x = to.x(), preview_.lights[i].y = to.y();
          break;
        case ArenaSelection::Kind::Start:
          preview_.starts.front().x = to.x(), preview_.starts.front().y = to.y();
          break;
        case ArenaSelection::Kind::None:
          break;
      }
      break;
    }
    case Drag::Resize: {
      // The opposite corner stays put; sizes snap to the grid step, measured in the box's own frame.
      arena::Obstacle& o = preview_.obstacles[i];
      const QPointF corner = toLocal(o, obstacleCorners(o)[static_cast<std::size_t>(dragCorner_)]);
      const QPointF opposite = -corner;
      const QPointF p = toLocal(o, m);
      const double minSize = snap_ > 0 ? snap_ : kMinObstacleSize;
      const double sx = std::max(minSize, snapped(std::abs(p.x() - opposite.x())));
      const double sy = std::max(minSize, snapped(std::abs(p.y() - opposite.y())));
      const double cx = opposite.x() + (corner.x() > 0 ? sx : -sx) / 2;
      const double cy = opposite.y() + (corner.y() > 0 ? sy : -sy) / 2;
      const double c = std::cos(o.yaw), s = std::sin(o.yaw);
      o.x += c * cx - s * cy;
      o.y += s * cx + c * cy;
      o.sizeX = sx;
      o.sizeY = sy;
      break;
    }
    case Drag::None:
      break;
  }
  scene_->render(preview_, selection_, paths_, snap_);
  updateSidePanel();
  requestPaths();
}

void ArenaEditor::release(const QPointF& m) {
  move(m);
  dragging_ = false;
  const Drag drag = drag_;
  drag_ = Drag::None;
  if (preview_ == arena_) {
    refresh();
    return;
  }
  applyEdit(preview_, drag == Drag::Create   ? tr("Add obstacle")
                      : drag == Drag::Resize ? tr("Resize obstacle")
                                             : tr("Move"));
}

}  // namespace recolab::widgets
