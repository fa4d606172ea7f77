// SPDX-License-Identifier: GPL-3.0-or-later
#include "robot_inspector.hpp"

#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsView>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTabWidget>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "printed_parts_switch.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/brain/brain.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"

namespace recolab::widgets {

namespace {
constexpr double kNeuronRadius = 11.0;   ///< px
constexpr double kLayerSpacing = 190.0;  ///< px between the input, hidden and output columns
constexpr double kNeuronSpacing = 34.0;  ///< px between neurons of one column
constexpr double kMaxPenWidth = 5.0;     ///< px for the largest |weight|
constexpr double kMinPenWidth = 0.4;     ///< px so that tiny weights stay visible
constexpr double kSelfLoopSize = 14.0;   ///< px
constexpr double kFloorMargin = 0.3;     ///< m of floor around the robot in the 3D view

enum PartColumn { kPart, kType, kSlot, kOrientation, kParams, kPartColumns };

QString neuronTypeName(brain::NeuronType t) {
  switch (t) {
    case brain::NeuronType::Linear:
      return QStringLiteral("linear");
    case brain::NeuronType::Sigmoid:
      return QStringLiteral("sigmoid");
    case brain::NeuronType::Oscillator:
      return QStringLiteral("oscillator");
  }
  return {};
}

QTreeWidgetItem* bodyItem(const body::BodyNode& node) {
  auto* item = new QTreeWidgetItem;
  item->setText(kPart, QString::fromStdString(node.id));
  item->setText(kType, QString::fromUtf8(body::partSpec(node.type).name.data(),
                                         static_cast<int>(body::partSpec(node.type).name.size())));
  item->setText(kSlot, QString::number(node.parentSlot));
  item->setText(kOrientation, QStringLiteral("%1°").arg(node.orientation * 90));
  QStringList params;
  if (node.type == body::PartType::ParametricJoint && node.params.size() >= 2) {
    const body::BarParams bar = body::barParams(node.params);
    params << QStringLiteral("length %1 mm").arg(bar.length * 1000.0, 0, 'f', 1)
           << QStringLiteral("tilt %1°").arg(bar.tiltRad * 180.0 / std::numbers::pi, 0, 'f', 1);
  } else {
    for (double p : node.params) params << QString::number(p, 'f', 3);
  }
  item->setText(kParams, params.join(QStringLiteral(", ")));
  for (const auto& child : node.children) item->addChild(bodyItem(child));
  return item;
}
}  // namespace

RobotInspector::RobotInspector(QWidget* parent) : QWidget(parent) {
  tree_ = new QTreeWidget(this);
  tree_->setColumnCount(kPartColumns);
  tree_->setHeaderLabels({tr("part"), tr("type"), tr("slot"), tr("orientation"), tr("parameters")});
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  brainScene_ = new QGraphicsScene(this);
  brainView_ = new QGraphicsView(brainScene_, this);
  brainView_->setRenderHint(QPainter::Antialiasing);
  brainView_->setDragMode(QGraphicsView::ScrollHandDrag);
  report_ = new QLabel(this);
  report_->setWordWrap(true);
  report_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  report_->setAlignment(Qt::AlignTop | Qt::AlignLeft);

  // The robot as it stands at t = 0, in the replay's 3D view with its Printed parts switch.
  auto* page3d = new QWidget(this);
  view_ = new RobotView3D(page3d);
  printedParts_ = new PrintedPartsSwitch(view_, page3d);
  auto* partsButton = new QToolButton(page3d);
  partsButton->setDefaultAction(printedParts_->action());
  auto* frameButton = new QToolButton(page3d);
  frameButton->setText(tr("Frame the robot"));
  frameButton->setToolTip(tr("Point the camera at the whole robot again"));
  connect(frameButton, &QToolButton::clicked, this, [this] { view_->frameRobot(0); });
  auto* controls = new QHBoxLayout;
  controls->addWidget(partsButton);
  controls->addWidget(frameButton);
  controls->addStretch(1);
  auto* layout3d = new QVBoxLayout(page3d);
  layout3d->setContentsMargins(0, 0, 0, 0);
  layout3d->addWidget(view_, 1);
  layout3d->addLayout(controls);
  layout3d->addWidget(printedParts_->message());

  tabs_ = new QTabWidget(this);
  tabs_->addTab(tree_, tr("Body"));
  tabs_->addTab(brainView_, tr("Brain"));
  tabs_->addTab(page3d, tr("3D"));
  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(tabs_);
  splitter->addWidget(report_);
  splitter->setStretchFactor(0, 4);
  splitter->setStretchFactor(1, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(splitter);
  clear();
}

void RobotInspector::clear() {
  tree_->clear();
  brainScene_->clear();
  view_->clearRobots();
  neuronItems_ = connectionItems_ = 0;
  robotId_ = 0;
  report_->setText(tr("No robot selected."));
}

void RobotInspector::setRobot(const robot::Robot& robot, const body::BodyConstraints& constraints) {
  clear();
  fillBody(robot.body);
  fillBrain(robot.brain);
  fillReport(robot, constraints);
  fillView(robot);
  robotId_ = robot.provenance.id;
}

void RobotInspector::fillView(const robot::Robot& robot) {
  // A floor (no walls) reaching kFloorMargin beyond the robot standing at the origin, as at t = 0.
  const double reach = body::assemble(robot.body).footprintRadius();
  arena::Arena floor;
  floor.sizeX = floor.sizeY = 2.0 * (reach + kFloorMargin);
  floor.wallHeight = 0.0;
  view_->setArena(floor);
  view_->addRobot(robot, ReplayPanel::robotColour(0));
  view_->frameRobot(0);
}

QString RobotInspector::constraintReport() const {
  return report_->text();
}

void RobotInspector::fillBody(const body::Body& body) {
  tree_->addTopLevelItem(bodyItem(body.root));
  tree_->expandAll();
}

void RobotInspector::fillBrain(const brain::BrainGenome& brain) {
  // Columns: inputs, hidden, outputs; neurons in genome order within a column.
  std::map<std::string, QPointF> position;
  int rows[3] = {0, 0, 0};
  for (const auto& n : brain.neurons) {
    const int column = static_cast<int>(n.layer);
    position[n.id] = QPointF(column * kLayerSpacing, rows[column]++ * kNeuronSpacing);
  }
  const int tallest = *std::max_element(std::begin(rows), std::end(rows));
  for (auto& [id, p] : position) {
    // Centre each column vertically against the tallest one.
    const int column = static_cast<int>(std::lround(p.x() / kLayerSpacing));
    p.ry() += (tallest - rows[column]) * kNeuronSpacing / 2.0;
  }
  double maxWeight = 0.0;
  for (const auto& c : brain.connections) maxWeight = std::max(maxWeight, std::abs(c.weight));

  for (const auto& c : brain.connections) {
    const auto from = position.find(c.src), to = position.find(c.dest);
    if (from == position.end() || to == position.end()) continue;
    const double share = maxWeight > 0.0 ? std::abs(c.weight) / maxWeight : 0.0;
    QPen pen(c.weight >= 0.0 ? QColor(200, 40, 40) : QColor(40, 80, 200),
             kMinPenWidth + share * (kMaxPenWidth - kMinPenWidth));
    QPainterPath path;
    if (c.src == c.dest) {
      // A self connection: a small loop above the neuron.
      const QPointF p = from->second;
      path.addEllipse(QRectF(p.x() - kSelfLoopSize / 2, p.y() - kNeuronRadius - kSelfLoopSize, kSelfLoopSize,
                             kSelfLoopSize));
    } else {
      // Curved so that recurrent pairs (a→b and b→a) are both visible.
      const QPointF a = from->second, b = to->second, mid = (a + b) / 2.0;
      const QPointF normal(-(b - a).y(), (b - a).x());
      const double length = std::hypot(normal.x(), normal.y());
      path.moveTo(a);
      path.quadTo(mid + (length > 0 ? normal / length * 12.0 : QPointF()), b);
    }
    auto* item = brainScene_->addPath(path, pen);
    item->setZValue(-1);
    item->setToolTip(QStringLiteral("%1 → %2: %3")
                         .arg(QString::fromStdString(c.src), QString::fromStdString(c.dest))
                         .arg(c.weight, 0, 'f', 3));
    ++connectionItems_;
  }
  for (const auto& n : brain.neurons) {
    const QPointF p = position[n.id];
    const QColor fill = n.layer == brain::Layer::Input    ? QColor(170, 220, 170)
                        : n.layer == brain::Layer::Output ? QColor(240, 200, 130)
                                                          : QColor(200, 200, 240);
    auto* item = brainScene_->addEllipse(
        QRectF(p.x() - kNeuronRadius, p.y() - kNeuronRadius, 2 * kNeuronRadius, 2 * kNeuronRadius),
        QPen(Qt::black), fill);
    item->setToolTip(
        QStringLiteral("%1 (%2)\npart %3, io %4\nbias %5, gain %6")
            .arg(QString::fromStdString(n.id), neuronTypeName(n.type), QString::fromStdString(n.bodyPartId))
            .arg(n.ioId)
            .arg(n.bias, 0, 'f', 3)
            .arg(n.gain, 0, 'f', 3));
    auto* label = brainScene_->addSimpleText(QString::fromStdString(n.id));
    const double dx = n.layer == brain::Layer::Input ? -label->boundingRect().width() - kNeuronRadius - 4
                                                     : kNeuronRadius + 4;
    label->setPos(p.x() + dx, p.y() - label->boundingRect().height() / 2);
    ++neuronItems_;
  }
  brainScene_->setSceneRect(brainScene_->itemsBoundingRect().adjusted(-10, -10, 10, 10));
}

void RobotInspector::fillReport(const robot::Robot& robot, const body::BodyConstraints& constraints) {
  const body::BodyStats s = body::stats(robot.body);
  auto limit = [](int value, int max) {
    const QString bound = max > 0 ? QString::number(max) : QStringLiteral("∞");
    const bool ok = max <= 0 || value <= max;
    return QStringLiteral("%1 / %2%3")
        .arg(value)
        .arg(bound, ok ? QString() : QStringLiteral("  ✗ over the limit"));
  };
  QStringList lines;
  if (robot.provenance.id != 0)  // so the user sees which robot every view shows
    lines << tr("Robot %1 (born in generation %2)").arg(robot.provenance.id).arg(robot.provenance.generation);
  lines << tr("Parts: %1").arg(limit(s.parts, constraints.maxParts))
        << tr("Motors: %1").arg(limit(s.motors, constraints.maxMotors))
        << tr("Sensors: %1").arg(limit(s.sensors, constraints.maxSensors))
        << tr("Brain: %1 neurons (%2 in, %3 hidden, %4 out), %5 connections, %6")
               .arg(robot.brain.neurons.size())
               .arg(robot.brain.count(brain::Layer::Input))
               .arg(robot.brain.count(brain::Layer::Hidden))
               .arg(robot.brain.count(brain::Layer::Output))
               .arg(robot.brain.connections.size())
               .arg(QString::fromLatin1(brain::kindName(robot.brain.kind)));
  const auto bodyProblem = body::checkBody(robot.body, constraints);
  lines << (bodyProblem ? tr("Body check: ✗ %1").arg(QString::fromStdString(*bodyProblem))
                        : tr("Body check: ✓ passes"));
  const auto robotProblem = robot::checkRobot(robot, constraints);
  lines << (robotProblem ? tr("Robot check: ✗ %1").arg(QString::fromStdString(*robotProblem))
                         : tr("Robot check: ✓ brain matches body"));
  report_->setText(lines.join(QLatin1Char('\n')));
}

}  // namespace recolab::widgets
