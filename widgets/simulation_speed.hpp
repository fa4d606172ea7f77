// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// How fast this computer simulates an experiment's robots, measured once per kind of simulation (engine,
// simulation settings, body settings, arena) in a worker thread and kept for the session: what the parameter
// editor's cost estimate turns simulated seconds into wall time with.

#include <QHash>
#include <QObject>
#include <QString>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "recolab/evolution/experiment.hpp"

namespace recolab::widgets {

class SimulationSpeed : public QObject {
  Q_OBJECT
 public:
  /// The one measurer (a child of the application, which waits for its measurements when it ends).
  static SimulationSpeed& instance();
  ~SimulationSpeed() override;

  /// Which measurement an experiment needs: its settings that change the speed.
  static QString key(const evolution::Experiment& e);
  /// Simulated seconds per wall second of one thread, if measured.
  std::optional<double> speed(const QString& key) const;
  /// Measures `e` in a worker thread unless it is measured or being measured; measured() follows.
  void request(const evolution::Experiment& e);

 signals:
  void measured(const QString& key, double speed);

 private:
  explicit SimulationSpeed(QObject* parent);
  QHash<QString, double> speeds_;
  QHash<QString, bool> pending_;
  std::vector<std::thread> workers_;
};

}  // namespace recolab::widgets
