// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The "Printed parts" switch of a 3D view, shared by the replay and the robot inspector: a checkable
/// action (key P while its owner or a child of it has the focus) that draws the view's robots as their
/// printed parts and servos or as the simulated boxes, and a message naming the parts drawn as boxes
/// because a design file cannot be read (hidden when there are none).

#include <QObject>

class QAction;
class QLabel;
class QWidget;

namespace recolab::widgets {

class RobotView3D;

class PrintedPartsSwitch : public QObject {
  Q_OBJECT
 public:
  /// The action is added to `owner` (its shortcut works in `owner` and its children); the message label
  /// is a child of `owner`, for the owner's layout.
  PrintedPartsSwitch(RobotView3D* view, QWidget* owner);

  QAction* action() const { return action_; }
  QLabel* message() const { return message_; }
  void setOn(bool on);
  bool isOn() const;

 private:
  void showProblems();

  RobotView3D* view_ = nullptr;
  QAction* action_ = nullptr;
  QLabel* message_ = nullptr;
};

}  // namespace recolab::widgets
