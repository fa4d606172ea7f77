// SPDX-License-Identifier: GPL-3.0-or-later
#include "printed_parts_switch.hpp"

#include <QAction>
#include <QLabel>
#include <QWidget>

#include "robot_view_3d.hpp"

namespace recolab::widgets {

PrintedPartsSwitch::PrintedPartsSwitch(RobotView3D* view, QWidget* owner) : QObject(owner), view_(view) {
  action_ = new QAction(tr("Printed parts"), owner);
  action_->setShortcut(Qt::Key_P);
  action_->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  action_->setCheckable(true);
  action_->setChecked(view_->partLook() == PartLook::PrintedParts);
  action_->setToolTip(tr(
      "Draw the printed parts and servos as built (RoboGen's designs) instead of the simulated boxes (P)"));
  owner->addAction(action_);
  connect(action_, &QAction::triggered, this, [this](bool on) { setOn(on); });

  message_ = new QLabel(owner);
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message_->setStyleSheet(QStringLiteral("color: #a03000;"));
  message_->hide();
  connect(view_, &RobotView3D::partLookProblemsChanged, this, &PrintedPartsSwitch::showProblems);
  showProblems();
}

void PrintedPartsSwitch::setOn(bool on) {
  action_->setChecked(on);  // (triggered() is not emitted: no loop back here)
  view_->setPartLook(on ? PartLook::PrintedParts : PartLook::Boxes);
}

bool PrintedPartsSwitch::isOn() const {
  return view_->partLook() == PartLook::PrintedParts;
}

void PrintedPartsSwitch::showProblems() {
  const QStringList problems = view_->partLookProblems();
  message_->setText(problems.join(QLatin1Char('\n')));
  message_->setToolTip(message_->text());
  message_->setVisible(!problems.isEmpty());
}

}  // namespace recolab::widgets
