// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The population of one generation as a table (id, birth generation, fitness, parts, motors, sensors).
// Selecting a row announces the robot; the main window points the inspector, genealogy and replay at it.

#include <QWidget>
#include <vector>

#include "recolab/evolution/run_store.hpp"

class QLabel;
class QTableWidget;

namespace recolab::widgets {

class PopulationTable : public QWidget {
  Q_OBJECT
 public:
  explicit PopulationTable(QWidget* parent = nullptr);

  /// Shows the ranked population of `generation` (keeps the selected robot selected if it is still there).
  void setPopulation(int generation, const std::vector<evolution::StoredRobot>& population);
  void clear();
  /// Selects the row of robot `id` (no signal if it is already selected); false if not shown.
  bool selectRobot(quint64 id);
  quint64 selectedRobot() const { return selected_; }
  /// The shown robot with this id, or nullptr.
  const evolution::StoredRobot* robot(quint64 id) const;
  const std::vector<evolution::StoredRobot>& population() const { return population_; }
  QTableWidget* table() const { return table_; }

 signals:
  void robotSelected(quint64 id);

 private:
  std::vector<evolution::StoredRobot> population_;
  quint64 selected_ = 0;
  QTableWidget* table_ = nullptr;
  QLabel* title_ = nullptr;
};

}  // namespace recolab::widgets
