// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The selected robot of the workbench: one state that every view reads and writes. The population table,
// the genealogy, the inspector and the replay all follow it, so they can never disagree about which robot
// is selected. Robot ids start at 1; 0 means "no robot selected".

#include <QObject>

namespace recolab::widgets {

class RobotSelection : public QObject {
  Q_OBJECT
 public:
  explicit RobotSelection(QObject* parent = nullptr) : QObject(parent) {}

  /// The selected robot's id, 0 if none.
  quint64 robot() const { return robot_; }
  /// Selects `id` (0 clears); changed() follows only if the selection changes.
  void select(quint64 id) {
    if (id == robot_) return;
    robot_ = id;
    emit changed(id);
  }
  void clear() { select(0); }

 signals:
  void changed(quint64 id);

 private:
  quint64 robot_ = 0;
};

}  // namespace recolab::widgets
