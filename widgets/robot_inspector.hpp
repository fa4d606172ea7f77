// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Inspector of one robot: its body tree (part type, slot, orientation, parameters), its brain as a
/// graph (neurons as nodes; connections coloured by sign and thickened by |weight|), the robot in 3D as
/// it stands at t = 0 (the replay's 3D view, with its Printed parts switch), and a constraint report
/// (body::checkBody, robot::checkRobot, and the part/motor/sensor counts against the limits).

#include <QWidget>

#include "recolab/body/body.hpp"
#include "recolab/robot/robot.hpp"

class QGraphicsScene;
class QGraphicsView;
class QLabel;
class QTabWidget;
class QTreeWidget;

namespace recolab::widgets {

class PrintedPartsSwitch;
class RobotView3D;

class RobotInspector : public QWidget {
  Q_OBJECT
 public:
  explicit RobotInspector(QWidget* parent = nullptr);

  void setRobot(const robot::Robot& robot, const body::BodyConstraints& constraints);
  void clear();
  /// The id of the robot shown, 0 if none.
  quint64 robotId() const { return robotId_; }

  /// For tests: the body tree, the brain graph's neuron and connection items, the report text.
  QTreeWidget* bodyTree() const { return tree_; }
  QGraphicsScene* brainScene() const { return brainScene_; }
  int neuronItemCount() const { return neuronItems_; }
  int connectionItemCount() const { return connectionItems_; }
  QString constraintReport() const;
  /// The 3D view (one robot, on a floor sized to it) and its Printed parts switch; the tabs (Body, Brain,
  /// 3D).
  RobotView3D* view() const { return view_; }
  PrintedPartsSwitch* printedParts() const { return printedParts_; }
  QTabWidget* tabs() const { return tabs_; }

 private:
  void fillBody(const body::Body& body);
  void fillBrain(const brain::BrainGenome& brain);
  void fillReport(const robot::Robot& robot, const body::BodyConstraints& constraints);
  void fillView(const robot::Robot& robot);

  QTreeWidget* tree_ = nullptr;
  QGraphicsScene* brainScene_ = nullptr;
  QGraphicsView* brainView_ = nullptr;
  QLabel* report_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  RobotView3D* view_ = nullptr;
  PrintedPartsSwitch* printedParts_ = nullptr;
  quint64 robotId_ = 0;
  int neuronItems_ = 0;
  int connectionItems_ = 0;
};

}  // namespace recolab::widgets
