// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The population of one generation as a table (id, birth generation, fitness, parts, motors, sensors).
// The table follows a RobotSelection (its own, or one shared with the other views): selecting a row selects
// that robot, and a robot selected elsewhere is highlighted if it is in the table (else no row is).

#include <QWidget>
#include <vector>

#include "recolab/evolution/run_store.hpp"

class QLabel;
class QTableWidget;

namespace recolab::widgets {

class RobotSelection;

class PopulationTable : public QWidget {
  Q_OBJECT
 public:
  explicit PopulationTable(QWidget* parent = nullptr);

  /// Follows `selection` from now on (shared with other views; the table's own selection until then).
  void setSelection(RobotSelection* selection);
  RobotSelection* selection() const { return selection_; }

  /// Shows the ranked population of `generation` (keeps the selected robot selected if it is still there).
  void setPopulation(int generation, const std::vector<evolution::StoredRobot>& population);
  void clear();
  /// Selects robot `id` (no robotSelected signal); false, leaving the selection unchanged, if not shown.
  bool selectRobot(quint64 id);
  /// The selected robot if the table shows it, else 0.
  quint64 selectedRobot() const;
  /// The shown robot with this id, or nullptr.
  const evolution::StoredRobot* robot(quint64 id) const;
  const std::vector<evolution::StoredRobot>& population() const { return population_; }
  QTableWidget* table() const { return table_; }

 signals:
  /// The user selected this robot's row (after the selection has changed).
  void robotSelected(quint64 id);

 private:
  /// Highlights the selected robot's row, or no row if it is not shown.
  void followSelection();

  std::vector<evolution::StoredRobot> population_;
  RobotSelection* selection_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* title_ = nullptr;
};

}  // namespace recolab::widgets
