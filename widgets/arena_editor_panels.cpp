// SPDX-License-Identifier: GPL-3.0-or-later
// The arena editor's toolbar and side panel: building them, the edits typed in the side panel's fields, and
// showing the selection and the planned A* paths there.
#include <QAction>
#include <QActionGroup>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QStackedWidget>
#include <QToolBar>
#include <cmath>
#include <string_view>

#include "arena_editor.hpp"
#include "file_paths.hpp"

namespace recolab::widgets {

namespace {

constexpr double kRotateStepDeg = 15.0;  // toolbar rotate buttons
constexpr int kSidePanelWidth = 300;     // px, fixed: long path reports wrap instead of widening it
constexpr int kDecimals = 3;             // of every field: millimetres

QDoubleSpinBox* metreBox(double lo, double hi, double step, const QString& suffix = QStringLiteral(" m")) {
  auto* box = new QDoubleSpinBox;
  box->setRange(lo, hi);
  box->setDecimals(kDecimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  box->setKeyboardTracking(false);
  return box;
}

// The largest arena's half side: the reach of a position field, and of a number the file leaves unbounded.
double maxReach() {
  return arena::arenaNumber("/size").range.max / 2;
}

// A field for the arena file's number at `pointer`, over the values the file may give it (arenaNumbers()):
// an arena the editor opens shows, and keeps, what its file says.
QDoubleSpinBox* numberBox(std::string_view pointer, double step) {
  const arena::ArenaNumber& f = arena::arenaNumber(pointer);
  const ValueRange& r = f.range;
  const double lo =
      std::isfinite(r.min) ? r.min + (r.minOpen ? std::pow(10.0, -kDecimals) : 0.0) : -maxReach();
  const double hi = std::isfinite(r.max) ? r.max : maxReach();
  return metreBox(lo, hi, step, f.unit.empty() ? QString() : QStringLiteral(" ") + QString::fromUtf8(f.unit));
}

// A position field (m): anywhere in the largest arena.
QDoubleSpinBox* positionBox() {
  return metreBox(-maxReach(), maxReach(), 0.05);
}

}  // namespace

void ArenaEditor::buildToolbar() {
  auto* bar = new QToolBar(this);
  toolBar_ = bar;
  layout()->addWidget(bar);
  bar->addAction(tr("Open…"), this, [this] {
    if (!confirmReplace()) return;
    const QString f = QFileDialog::getOpenFileName(this, tr("Open arena"), {}, tr("Arena (*.json)"));
    if (!f.isEmpty()) loadFile(toPath(f));
  });
  bar->addAction(tr("Save…"), this, [this] { saveAs(); });
  bar->addSeparator();
  // Fixed labels: QUndoStack's own actions rename themselves ("Undo move"), which reflowed the toolbar under
  // the mouse. What would be undone goes in the tooltip.
  undoAction_ = bar->addAction(tr("Undo"), &undo_, &QUndoStack::undo);
  undoAction_->setShortcut(QKeySequence::Undo);
  redoAction_ = bar->addAction(tr("Redo"), &undo_, &QUndoStack::redo);
  redoAction_->setShortcut(QKeySequence::Redo);
  const auto updateUndo = [this] {
    undoAction_->setEnabled(undo_.canUndo());
    redoAction_->setEnabled(undo_.canRedo());
    undoAction_->setToolTip(undo_.canUndo() ? tr("Undo: %1").arg(undo_.undoText()) : tr("Nothing to undo"));
    redoAction_->setToolTip(undo_.canRedo() ? tr("Redo: %1").arg(undo_.redoText()) : tr("Nothing to redo"));
  };
  connect(&undo_, &QUndoStack::indexChanged, this, updateUndo);
  connect(&undo_, &QUndoStack::cleanChanged, this, updateUndo);
  updateUndo();
  bar->addSeparator();

  tools_ = new QActionGroup(this);
  const std::pair<Tool, QString> tools[] = {{Tool::Select, tr("Select/move")},
                                            {Tool::Obstacle, tr("Obstacle")},
                                            {Tool::Start, tr("Start")},
                                            {Tool::Goal, tr("Goal")},
                                            {Tool::Light, tr("Light")}};
  for (const auto& [tool, name] : tools) {
    QAction* a = bar->addAction(name);
    a->setCheckable(true);
    a->setData(static_cast<int>(tool));
    a->setChecked(tool == Tool::Select);
    tools_->addAction(a);
  }
  connect(tools_, &QActionGroup::triggered, this,
          [this](QAction* a) { setTool(static_cast<Tool>(a->data().toInt())); });
  bar->addSeparator();
  bar->addAction(tr("Rotate −15°"), this, [this] { rotateSelected(-kRotateStepDeg); });
  bar->addAction(tr("Rotate +15°"), this, [this] { rotateSelected(kRotateStepDeg); });
  QAction* del = bar->addAction(tr("Delete"), this, [this] { deleteSelected(); });
  del->setShortcut(QKeySequence::Delete);
  del->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(del);
  bar->addSeparator();
  bar->addAction(tr("Fit"), this, [this] { fitView(); })
      ->setToolTip(tr("Show the whole arena (the wheel zooms)"));
}

QWidget* ArenaEditor::buildSidePanel() {
  auto* side = new QWidget;
  auto* sideScroll = new QScrollArea(this);
  sideScroll->setWidgetResizable(true);
  sideScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  sideScroll->setFrameShape(QFrame::NoFrame);
  sideScroll->setFixedWidth(kSidePanelWidth);
  sideScroll->setWidget(side);
  auto* form = new QFormLayout(side);
  sizeX_ = numberBox("/size", 0.1);
  sizeY_ = numberBox("/size", 0.1);
  snapBox_ = metreBox(0.0, 1.0, 0.01);
  snapBox_->setSpecialValueText(tr("off"));
  auto* radius = metreBox(0.0, 1.0, 0.01);
  radius->setValue(robotRadius_);
  form->addRow(tr("Arena width (x)"), sizeX_);
  form->addRow(tr("Arena depth (y)"), sizeY_);
  form->addRow(tr("Grid / snap"), snapBox_);
  form->addRow(tr("Robot radius (A*)"), radius);
  const auto sizeEdited = [this] {
    if (!updatingPanel_) setArenaSize(sizeX_->value(), sizeY_->value());
  };
  connect(sizeX_, &QDoubleSpinBox::editingFinished, this, sizeEdited);
  connect(sizeY_, &QDoubleSpinBox::editingFinished, this, sizeEdited);
  connect(snapBox_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!updatingPanel_) setSnapStep(v);
  });
  connect(radius, &QDoubleSpinBox::valueChanged, this, [this](double v) { setRobotRadius(v); });

  // Per-selection fields.
  itemPanel_ = new QStackedWidget(side);
  itemPanel_->addWidget(
      new QLabel(tr("Click an item to edit it.\nObstacle tool: click or drag a box.\n"
                    "Drag a selected box's corner to resize it.")));
  auto* obstaclePage = new QWidget;
  auto* of = new QFormLayout(obstaclePage);
  obX_ = positionBox();
  obY_ = positionBox();
  obSizeX_ = numberBox("/obstacles/*/size", 0.05);
  obSizeY_ = numberBox("/obstacles/*/size", 0.05);
  obYaw_ = metreBox(-360.0, 360.0, kRotateStepDeg, QStringLiteral(" °"));
  of->addRow(tr("Centre x"), obX_);
  of->addRow(tr("Centre y"), obY_);
  of->addRow(tr("Size x"), obSizeX_);
  of->addRow(tr("Size y"), obSizeY_);
  of->addRow(tr("Yaw"), obYaw_);
  for (QDoubleSpinBox* box : {obX_, obY_, obSizeX_, obSizeY_, obYaw_}) {
    connect(box, &QDoubleSpinBox::editingFinished, this, [this] {
      if (updatingPanel_ || selection_.kind != ArenaSelection::Kind::Obstacle) return;
      arena::Arena after = arena_;
      arena::Obstacle& o = after.obstacles[static_cast<std::size_t>(selection_.index)];
      o.x = obX_->value();
      o.y = obY_->value();
      o.sizeX = obSizeX_->value();
      o.sizeY = obSizeY_->value();
      o.yaw = obYaw_->value() / kDegPerRad;
      if (after != arena_) applyEdit(after, tr("Edit obstacle"));
    });
  }
  itemPanel_->addWidget(obstaclePage);
  auto* goalPage = new QWidget;
  auto* gf = new QFormLayout(goalPage);
  goalName_ = new QLineEdit;
  goalRadius_ = numberBox("/goals/*/radius", 0.01);
  goalX_ = positionBox();
  goalY_ = positionBox();
  gf->addRow(tr("Name"), goalName_);
  gf->addRow(tr("x"), goalX_);
  gf->addRow(tr("y"), goalY_);
  gf->addRow(tr("Radius"), goalRadius_);
  connect(goalName_, &QLineEdit::editingFinished, this, &ArenaEditor::itemFieldsEdited);
  itemPanel_->addWidget(goalPage);
  auto* startPage = new QWidget;
  auto* sf = new QFormLayout(startPage);
  startX_ = positionBox();
  startY_ = positionBox();
  startYaw_ = metreBox(-360.0, 360.0, kRotateStepDeg, QStringLiteral(" °"));
  sf->addRow(tr("Start x"), startX_);
  sf->addRow(tr("Start y"), startY_);
  sf->addRow(tr("Start heading"), startYaw_);
  itemPanel_->addWidget(startPage);
  auto* lightPage = new QWidget;
  auto* lf = new QFormLayout(lightPage);
  lightX_ = positionBox();
  lightY_ = positionBox();
  lightZ_ = numberBox("/lights/*/z", 0.05);
  lightIntensity_ = numberBox("/lights/*/intensity", 0.1);
  lf->addRow(new QLabel(tr("Light source (drag to move).")));
  lf->addRow(tr("x"), lightX_);
  lf->addRow(tr("y"), lightY_);
  lf->addRow(tr("Height z"), lightZ_);
  lf->addRow(tr("Intensity"), lightIntensity_);
  itemPanel_->addWidget(lightPage);
  const std::pair<QDoubleSpinBox*, const char*> itemFields[] = {
      {goalX_, "goalX"},           {goalY_, "goalY"},
      {goalRadius_, "goalRadius"}, {startX_, "startX"},
      {startY_, "startY"},         {startYaw_, "startYaw"},
      {lightX_, "lightX"},         {lightY_, "lightY"},
      {lightZ_, "lightZ"},         {lightIntensity_, "lightIntensity"}};
  for (const auto& [box, name] : itemFields) {
    box->setObjectName(QString::fromLatin1(name));
    connect(box, &QDoubleSpinBox::editingFinished, this, &ArenaEditor::itemFieldsEdited);
  }
  goalName_->setObjectName(QStringLiteral("goalName"));
  form->addRow(itemPanel_);

  pathReport_ = new QLabel(side);
  pathReport_->setWordWrap(true);
  pathReport_->setTextFormat(Qt::RichText);
  form->addRow(tr("A* paths"), pathReport_);
  return sideScroll;
}

void ArenaEditor::itemFieldsEdited() {
  if (updatingPanel_) return;
  arena::Arena after = arena_;
  const auto i = static_cast<std::size_t>(selection_.index);
  QString text;
  switch (selection_.kind) {
    case ArenaSelection::Kind::Goal: {
      arena::Goal& g = after.goals[i];
      g.name = goalName_->text().trimmed().toStdString();
      g.x = goalX_->value();
      g.y = goalY_->value();
      g.radius = goalRadius_->value();
      text = tr("Edit goal");
      break;
    }
    case ArenaSelection::Kind::Start: {
      arena::Pose2& p = after.starts.front();
      p.x = startX_->value();
      p.y = startY_->value();
      p.yaw = startYaw_->value() / kDegPerRad;
      text = tr("Edit start");
      break;
    }
    case ArenaSelection::Kind::Light: {
      arena::Light& l = after.lights[i];
      l.x = lightX_->value();
      l.y = lightY_->value();
      l.z = lightZ_->value();
      l.intensity = lightIntensity_->value();
      text = tr("Edit light");
      break;
    }
    case ArenaSelection::Kind::Obstacle:
    case ArenaSelection::Kind::None:
      return;
  }
  if (after != arena_) applyEdit(after, text);
}

void ArenaEditor::updateSidePanel() {
  updatingPanel_ = true;
  sizeX_->setValue(arena_.sizeX);
  sizeY_->setValue(arena_.sizeY);
  snapBox_->setValue(snap_);
  const arena::Arena& a = shown();
  switch (selection_.kind) {
    case ArenaSelection::Kind::Obstacle: {
      const arena::Obstacle& o = a.obstacles[static_cast<std::size_t>(selection_.index)];
      obX_->setValue(o.x);
      obY_->setValue(o.y);
      obSizeX_->setValue(o.sizeX);
      obSizeY_->setValue(o.sizeY);
      obYaw_->setValue(o.yaw * kDegPerRad);
      itemPanel_->setCurrentIndex(1);
      break;
    }
    case ArenaSelection::Kind::Goal: {
      const arena::Goal& g = a.goals[static_cast<std::size_t>(selection_.index)];
      goalName_->setText(QString::fromStdString(g.name));
      goalX_->setValue(g.x);
      goalY_->setValue(g.y);
      goalRadius_->setValue(g.radius);
      itemPanel_->setCurrentIndex(2);
      break;
    }
    case ArenaSelection::Kind::Start:
      startX_->setValue(a.start().x);
      startY_->setValue(a.start().y);
      startYaw_->setValue(a.start().yaw * kDegPerRad);
      itemPanel_->setCurrentIndex(3);
      break;
    case ArenaSelection::Kind::Light: {
      const arena::Light& l = a.lights[static_cast<std::size_t>(selection_.index)];
      lightX_->setValue(l.x);
      lightY_->setValue(l.y);
      lightZ_->setValue(l.z);
      lightIntensity_->setValue(l.intensity);
      itemPanel_->setCurrentIndex(4);
      break;
    }
    case ArenaSelection::Kind::None:
      itemPanel_->setCurrentIndex(0);
      break;
  }
  updatingPanel_ = false;
}

void ArenaEditor::updatePathReport() {
  if (paths_.empty()) {
    pathReport_->setText(tr("<i>no goals</i>"));
    return;
  }
  QStringList lines;
  for (const GoalPath& p : paths_) {
    const QString name = p.goal.empty() ? tr("(unnamed)") : QString::fromStdString(p.goal).toHtmlEscaped();
    if (p.reachable)
      lines << tr("%1: %2 m").arg(name).arg(p.length, 0, 'f', 2);
    else
      lines << tr("<span style='color:#c82828'>%1: unreachable%2</span>")
                   .arg(name,
                        p.reason.isEmpty() ? QString() : QStringLiteral(" — ") + p.reason.toHtmlEscaped());
  }
  lines << tr("<small>planned in %1 ms on a worker</small>").arg(planMs_, 0, 'f', 1);
  pathReport_->setText(lines.join(QStringLiteral("<br>")));
}

}  // namespace recolab::widgets
