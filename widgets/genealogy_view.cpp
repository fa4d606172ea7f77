// SPDX-License-Identifier: GPL-3.0-or-later
#include "genealogy_view.hpp"

#include <QApplication>
#include <QGraphicsEllipseItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsView>
#include <QLabel>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <set>

#include "robot_selection.hpp"

namespace recolab::widgets {

namespace {
constexpr double kNodeRadius = 9.0;      ///< px (scene units)
constexpr double kColumnSpacing = 34.0;  ///< px between robots of one generation
constexpr double kRowSpacing = 56.0;     ///< px between generations
constexpr double kLabelMargin = 80.0;    ///< px left of the graph for generation labels
constexpr int kIdKey = 0;                ///< QGraphicsItem::data key holding the robot id

/// Blue (worst) to red (best), via the hue circle.
QColor fitnessColour(double f, double lo, double hi) {
  const double u = hi > lo ? std::clamp((f - lo) / (hi - lo), 0.0, 1.0) : 1.0;
  constexpr double kBlueHue = 240.0 / 360.0;
  return QColor::fromHsvF(static_cast<float>(kBlueHue * (1.0 - u)), 0.75f, 0.95f);
}
}  // namespace

FounderStats founderStats(const std::vector<evolution::StoredRobot>& robots,
                          const std::vector<std::uint64_t>& population) {
  std::map<std::uint64_t, const robot::Provenance*> byId;
  for (const auto& r : robots) byId[r.robot.provenance.id] = &r.robot.provenance;
  // Founder contributions of each robot, memoised: a robot without known parents is its own founder.
  std::map<std::uint64_t, std::map<std::uint64_t, double>> memo;
  std::function<const std::map<std::uint64_t, double>&(std::uint64_t)> contributions =
      [&](std::uint64_t id) -> const std::map<std::uint64_t, double>& {
    if (auto it = memo.find(id); it != memo.end()) return it->second;
    std::map<std::uint64_t, double> share;
    std::vector<std::uint64_t> parents;
    if (auto it = byId.find(id); it != byId.end())
      for (auto p : it->second->parents)
        if (byId.count(p) && p != id) parents.push_back(p);
    if (parents.empty()) {
      share[id] = 1.0;
    } else {
      for (auto p : parents)
        for (const auto& [founder, s] : contributions(p))
          share[founder] += s / static_cast<double>(parents.size());
    }
    return memo[id] = std::move(share);
  };
  std::map<std::uint64_t, double> total;
  for (auto id : population)
    for (const auto& [founder, s] : contributions(id))
      total[founder] += s / static_cast<double>(population.size());
  FounderStats out;
  out.distinctFounders = static_cast<int>(total.size());
  double sumSquares = 0.0;
  for (const auto& [founder, p] : total) sumSquares += p * p;
  out.effectiveFounders = sumSquares > 0.0 ? 1.0 / sumSquares : 0.0;
  return out;
}

GenealogyView::GenealogyView(QWidget* parent) : QWidget(parent) {
  scene_ = new QGraphicsScene(this);
  view_ = new QGraphicsView(scene_, this);
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setDragMode(QGraphicsView::ScrollHandDrag);
  view_->viewport()->installEventFilter(this);
  stats_ = new QLabel(this);
  stats_->setWordWrap(true);
  stats_->setText(tr("No run loaded."));
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(stats_);
  layout->addWidget(view_, 1);
  setSelection(new RobotSelection(this));
}

void GenealogyView::setSelection(RobotSelection* selection) {
  if (!selection || selection == selection_) return;
  if (selection_) disconnect(selection_, nullptr, this, nullptr);
  selection_ = selection;
  connect(selection_, &RobotSelection::changed, this, [this] { followSelection(); });
  followSelection();
}

void GenealogyView::followSelection() {
  const quint64 selected = selection_->robot();
  // While none of these robots is selected, the family drawn stays (or, if it is gone, the newest robot's is
  // drawn), without a selection ring.
  if (robots_.count(selected))
    focus_ = selected;
  else if (!robots_.count(focus_))
    focus_ = robots_.empty() ? 0 : robots_.rbegin()->first;
  rebuild();
}

void GenealogyView::setRobots(const std::vector<evolution::StoredRobot>& robots) {
  robots_.clear();
  children_.clear();
  for (const auto& r : robots) robots_[r.robot.provenance.id] = r;
  for (const auto& [id, r] : robots_)
    for (auto p : r.robot.provenance.parents) children_[p].push_back(id);
  followSelection();
}

void GenealogyView::setStats(const std::vector<evolution::GenerationStats>& stats,
                             const std::vector<std::uint64_t>& population) {
  std::vector<evolution::StoredRobot> all;
  all.reserve(robots_.size());
  for (const auto& [id, r] : robots_) all.push_back(r);
  const FounderStats f = founderStats(all, population);
  QString text;
  if (!stats.empty())
    text = tr("Generation %1: inbreeding ΔF = %2 (Eq. 6.1).  ")
               .arg(stats.back().generation)
               .arg(stats.back().inbreeding, 0, 'f', 4);
  text += tr("Population of %1: %2 distinct founders, effective number of founders f_e = %3 (1/Σ p_i², p_i = "
             "founder "
             "i's expected gene share).")
              .arg(population.size())
              .arg(f.distinctFounders)
              .arg(f.effectiveFounders, 0, 'f', 2);
  stats_->setText(text);
}

void GenealogyView::selectRobot(quint64 id) {
  if (!robots_.count(id)) return;
  selection_->select(id);  // changed() redraws
}

quint64 GenealogyView::selectedRobot() const {
  return robots_.count(selection_->robot()) ? selection_->robot() : 0;
}

std::vector<quint64> GenealogyView::nodeIds() const {
  std::vector<quint64> ids;
  for (const auto& [id, pos] : nodePositions_) ids.push_back(id);
  return ids;
}

QString GenealogyView::statsText() const {
  return stats_->text();
}

QPoint GenealogyView::nodeViewportPosition(quint64 id) const {
  const auto it = nodePositions_.find(id);
  return it == nodePositions_.end() ? QPoint(-1, -1) : view_->mapFromScene(it->second);
}

void GenealogyView::rebuild() {
  scene_->clear();
  nodePositions_.clear();
  edges_.clear();
  if (!robots_.count(focus_)) return;
  const quint64 selected = selectedRobot();

  // Ancestors (up the parent links) and descendants (down the child links), breadth first.
  std::set<quint64> shown{focus_};
  auto walk = [&](auto next) {
    std::deque<quint64> queue{focus_};
    while (!queue.empty()) {
      const quint64 id = queue.front();
      queue.pop_front();
      for (quint64 n : next(id))
        if (robots_.count(n) && shown.insert(n).second) queue.push_back(n);
    }
  };
  walk([&](quint64 id) { return robots_.at(id).robot.provenance.parents; });
  walk([&](quint64 id) {
    const auto it = children_.find(id);
    return it == children_.end() ? std::vector<quint64>{} : it->second;
  });

  // Rows by birth generation, robots in id order within a row, rows centred.
  std::map<int, std::vector<quint64>> rows;
  double lo = 0, hi = 0;
  bool first = true;
  for (quint64 id : shown) {
    const auto& r = robots_.at(id);
    rows[r.robot.provenance.generation].push_back(id);
    const double f = r.result.score.fitness;
    lo = first ? f : std::min(lo, f);
    hi = first ? f : std::max(hi, f);
    first = false;
  }
  std::size_t widest = 0;
  for (const auto& [g, ids] : rows) widest = std::max(widest, ids.size());
  for (const auto& [g, ids] : rows) {
    const double offset =
        (static_cast<double>(widest) - static_cast<double>(ids.size())) * kColumnSpacing / 2.0;
    for (std::size_t i = 0; i < ids.size(); ++i)
      nodePositions_[ids[i]] = QPointF(kLabelMargin + offset + static_cast<double>(i) * kColumnSpacing,
                                       static_cast<double>(g) * kRowSpacing);
    auto* label = scene_->addSimpleText(tr("gen %1").arg(g));
    label->setPos(0.0, static_cast<double>(g) * kRowSpacing - label->boundingRect().height() / 2.0);
  }

  // Edges: every stored parent link between two robots shown.
  const QPen edgePen(QColor(120, 120, 120), 1.2);
  for (quint64 child : shown)
    for (quint64 parent : robots_.at(child).robot.provenance.parents)
      if (shown.count(parent)) {
        edges_.emplace_back(parent, child);
        scene_->addLine(QLineF(nodePositions_[parent], nodePositions_[child]), edgePen)->setZValue(-1);
      }

  // Nodes, coloured by fitness; the selection drawn with a thick outline.
  for (quint64 id : shown) {
    const auto& r = robots_.at(id);
    const QPointF c = nodePositions_[id];
    QPen outline(id == selected ? QColor(Qt::black) : QColor(60, 60, 60), id == selected ? 3.0 : 1.0);
    auto* node =
        scene_->addEllipse(QRectF(c.x() - kNodeRadius, c.y() - kNodeRadius, 2 * kNodeRadius, 2 * kNodeRadius),
                           outline, fitnessColour(r.result.score.fitness, lo, hi));
    node->setData(kIdKey, QVariant::fromValue(id));
    node->setToolTip(tr("robot %1 (generation %2)\nfitness %3\n%4")
                         .arg(id)
                         .arg(r.robot.provenance.generation)
                         .arg(r.result.score.fitness, 0, 'g', 5)
                         .arg(QString::fromStdString(r.robot.provenance.origin)));
  }
  auto* legend = scene_->addSimpleText(
      tr("fill: fitness, blue = lowest shown (%1) … red = highest (%2); bold ring: selected")
          .arg(lo, 0, 'g', 4)
          .arg(hi, 0, 'g', 4));
  legend->setPos(0.0, rows.begin()->first * kRowSpacing - kRowSpacing);
  scene_->setSceneRect(scene_->itemsBoundingRect().adjusted(-20, -20, 20, 20));
  view_->centerOn(nodePositions_[focus_]);
}

bool GenealogyView::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_->viewport() && event->type() == QEvent::MouseButtonPress)
    pressPosition_ = static_cast<QMouseEvent*>(event)->position().toPoint();
  if (watched == view_->viewport() && event->type() == QEvent::MouseButtonRelease) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    // A release after dragging the view is a pan, not a click.
    const bool click =
        (mouse->position().toPoint() - pressPosition_).manhattanLength() < QApplication::startDragDistance();
    if (mouse->button() == Qt::LeftButton && click) {
      const QPointF p = view_->mapToScene(mouse->position().toPoint());
      // Find the node first, by value: selecting redraws, which replaces nodePositions_.
      quint64 hit = 0;
      for (const auto& [id, c] : nodePositions_)
        if (std::hypot(p.x() - c.x(), p.y() - c.y()) <= kNodeRadius) {
          hit = id;
          break;
        }
      if (hit != 0) {
        selectRobot(hit);
        emit robotSelected(hit);
        return true;
      }
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace recolab::widgets
