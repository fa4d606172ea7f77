// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The genealogy of a run around one robot: its ancestors and descendants as a graph, generation
/// downwards, nodes coloured by fitness; click a node to select that robot. Beside it: the inbreeding
/// coefficient ΔF of the latest generation (thesis Eq. 6.1, from GenerationStats) and a diversity figure
/// measured from the genealogy itself — the effective number of founders of the latest population,
/// f_e = 1 / Σ_i p_i², where p_i is founder i's expected share of the population's genes (each parent passes
/// on an equal share; a founder is a robot without stored parents), and the count of distinct founders.
/// The view follows a RobotSelection (its own, or one shared with the other views): it draws the family of
/// the selected robot, and a click on a node selects that robot.

#include <QWidget>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "recolab/evolution/run_store.hpp"

class QGraphicsScene;
class QGraphicsView;
class QLabel;

namespace recolab::widgets {

class RobotSelection;

/// Founder statistics of a population (see the file comment).
struct FounderStats {
  int distinctFounders = 0;
  double effectiveFounders = 0.0;  ///< f_e = 1 / Σ p_i²; 0 for an empty population
};
/// Computes FounderStats for `population` (ids) from the parent links in `robots`.
FounderStats founderStats(const std::vector<evolution::StoredRobot>& robots,
                          const std::vector<std::uint64_t>& population);

class GenealogyView : public QWidget {
  Q_OBJECT
 public:
  explicit GenealogyView(QWidget* parent = nullptr);

  /// Follows `selection` from now on (shared with other views; the view's own selection until then).
  void setSelection(RobotSelection* selection);
  RobotSelection* selection() const { return selection_; }

  /// All robots of the run (e.g. RunStore::allRobots()). Draws the selected robot's family; while no robot
  /// of these is selected, the newest robot's family (without selecting it).
  void setRobots(const std::vector<evolution::StoredRobot>& robots);
  /// The run's statistics and its latest population (ids), for the ΔF and diversity figures.
  void setStats(const std::vector<evolution::GenerationStats>& stats,
                const std::vector<std::uint64_t>& population);
  /// Selects `id` and shows it with its ancestors and descendants (does not emit robotSelected); an id not
  /// in the genealogy leaves the selection unchanged.
  void selectRobot(quint64 id);
  /// The selected robot if the genealogy holds it, else 0.
  quint64 selectedRobot() const;
  /// The robot whose family is drawn (the selected one, or the newest while none of these is selected).
  quint64 focusRobot() const { return focus_; }

  /// What is drawn, for tests: node ids and (parent, child) edges.
  std::vector<quint64> nodeIds() const;
  const std::vector<std::pair<quint64, quint64>>& edges() const { return edges_; }
  /// Centre of a node in viewport coordinates (for clicking in tests), or (-1,-1).
  QPoint nodeViewportPosition(quint64 id) const;
  QString statsText() const;
  QGraphicsView* graphicsView() const { return view_; }

 signals:
  /// A click on a node selected this robot (after the selection has changed).
  void robotSelected(quint64 id);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild();
  void followSelection();

  QGraphicsScene* scene_ = nullptr;
  QGraphicsView* view_ = nullptr;
  QLabel* stats_ = nullptr;
  std::map<quint64, evolution::StoredRobot> robots_;
  std::map<quint64, std::vector<quint64>> children_;
  std::map<quint64, QPointF> nodePositions_;  ///< scene coordinates of the nodes drawn
  std::vector<std::pair<quint64, quint64>> edges_;
  RobotSelection* selection_ = nullptr;
  quint64 focus_ = 0;     ///< the robot whose family is drawn
  QPoint pressPosition_;  ///< viewport position of the last mouse press (tells clicks from drags)
};

}  // namespace recolab::widgets
