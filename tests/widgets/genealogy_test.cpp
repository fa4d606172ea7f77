// SPDX-License-Identifier: GPL-3.0-or-later
// Genealogy view: the graph drawn is exactly the stored parent links among the selected robot's ancestors
// and descendants; clicking a node selects that robot (the one clicked, also in a large genealogy where a
// redraw replaces every node); views sharing one selection agree; founder statistics match hand-computed
// values.

#include <QGraphicsView>
#include <QHBoxLayout>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>
#include <algorithm>
#include <set>

#include "genealogy_view.hpp"
#include "population_table.hpp"
#include "robot_selection.hpp"

using namespace recolab;
using recolab::widgets::GenealogyView;

namespace {

evolution::StoredRobot stored(std::uint64_t id, int generation, std::vector<std::uint64_t> parents,
                              double fitness) {
  evolution::StoredRobot r;
  r.robot.name = "r" + std::to_string(id);
  r.robot.provenance.id = id;
  r.robot.provenance.generation = generation;
  r.robot.provenance.parents = std::move(parents);
  r.robot.provenance.origin = r.robot.provenance.parents.empty() ? "random" : "mutation";
  r.result.robotId = id;
  r.result.score.fitness = fitness;
  return r;
}

/// A hand-made genealogy:
///   gen 0: 1, 2 (founders)
///   gen 1: 3 <- 1;  4 <- 1 + 2 (crossover);  6 <- 2
///   gen 2: 5 <- 3;  7 <- 4 + 6
std::vector<evolution::StoredRobot> family() {
  return {stored(1, 0, {}, 0.1),  stored(2, 0, {}, 0.2),  stored(3, 1, {1}, 0.3),   stored(4, 1, {1, 2}, 0.4),
          stored(5, 2, {3}, 0.5), stored(6, 1, {2}, 0.6), stored(7, 2, {4, 6}, 0.7)};
}

using Edges = std::set<std::pair<quint64, quint64>>;
Edges edgeSet(const GenealogyView& view) {
  return Edges(view.edges().begin(), view.edges().end());
}
std::set<quint64> nodeSet(const GenealogyView& view) {
  const auto ids = view.nodeIds();
  return {ids.begin(), ids.end()};
}

/// 8 generations of 12 robots; each has one or two parents in the generation before, so every robot's
/// family spans the whole graph and a redraw after a click replaces many nodes.
std::vector<evolution::StoredRobot> bigFamily() {
  constexpr std::uint64_t kWidth = 12;
  std::vector<evolution::StoredRobot> robots;
  std::uint64_t id = 1;
  for (int g = 0; g < 8; ++g)
    for (std::uint64_t i = 0; i < kWidth; ++i, ++id) {
      std::vector<std::uint64_t> parents;
      if (g > 0) {
        parents.push_back(id - kWidth - i + (i * 5 + static_cast<std::uint64_t>(g)) % kWidth);
        if (i % 3 == 0) parents.push_back(id - kWidth - i + (i + 7) % kWidth);
      }
      robots.push_back(stored(id, g, parents, 0.01 * static_cast<double>(id)));
    }
  return robots;
}

/// Scrolls node `id` into the middle of the view if it is near an edge or outside; its viewport position.
QPoint reveal(GenealogyView& view, quint64 id) {
  QGraphicsView* g = view.graphicsView();
  if (!g->viewport()->rect().adjusted(15, 15, -15, -15).contains(view.nodeViewportPosition(id)))
    g->centerOn(g->mapToScene(view.nodeViewportPosition(id)));
  return view.nodeViewportPosition(id);
}

/// The id of the row the population table highlights, 0 if none.
quint64 highlightedRow(const widgets::PopulationTable& table) {
  const auto items = table.table()->selectedItems();
  if (items.isEmpty()) return 0;
  return table.table()->item(items.front()->row(), 0)->data(Qt::DisplayRole).toULongLong();
}

}  // namespace

class GenealogyTest : public QObject {
  Q_OBJECT
 private slots:
  void showsAncestorsAndDescendants();
  void clickingANodeSelectsIt();
  void clickSelectsTheClickedRobotNotAnother();
  void sharedSelectionKeepsTableAndGenealogyInAgreement();
  void founderStatistics();
};

void GenealogyTest::showsAncestorsAndDescendants() {
  GenealogyView view;
  view.setRobots(family());

  // Robot 3: ancestor 1, descendant 5; siblings and cousins are not shown.
  view.selectRobot(3);
  QCOMPARE(nodeSet(view), (std::set<quint64>{1, 3, 5}));
  QCOMPARE(edgeSet(view), (Edges{{1, 3}, {3, 5}}));

  // Robot 7: both crossover lines back to both founders.
  view.selectRobot(7);
  QCOMPARE(nodeSet(view), (std::set<quint64>{1, 2, 4, 6, 7}));
  QCOMPARE(edgeSet(view), (Edges{{1, 4}, {2, 4}, {2, 6}, {4, 7}, {6, 7}}));

  // Founder 1: all its descendants; 4's other parent (2) is not an ancestor of 1, so that link is not drawn,
  // but 7 descends from 1 through 4, and its link from 6 is not drawn either.
  view.selectRobot(1);
  QCOMPARE(nodeSet(view), (std::set<quint64>{1, 3, 4, 5, 7}));
  QCOMPARE(edgeSet(view), (Edges{{1, 3}, {1, 4}, {3, 5}, {4, 7}}));
  QCOMPARE(view.edges().size(), std::size_t{4});  // each link once

  // Every edge drawn is a stored parent link (independent check against the input).
  for (const auto& [parent, child] : view.edges()) {
    const auto robots = family();
    const auto it = std::find_if(robots.begin(), robots.end(),
                                 [&](const auto& r) { return r.robot.provenance.id == child; });
    QVERIFY(it != robots.end());
    const auto& parents = it->robot.provenance.parents;
    QVERIFY(std::find(parents.begin(), parents.end(), parent) != parents.end());
  }

  // Unknown ids leave the selection unchanged.
  view.selectRobot(99);
  QCOMPARE(view.selectedRobot(), quint64{1});
}

void GenealogyTest::clickingANodeSelectsIt() {
  GenealogyView view;
  view.resize(600, 400);
  view.setRobots(family());
  view.selectRobot(7);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  QSignalSpy spy(&view, &GenealogyView::robotSelected);

  const QPoint at = view.nodeViewportPosition(4);
  QVERIFY(at.x() >= 0);
  QTest::mouseClick(view.graphicsView()->viewport(), Qt::LeftButton, {}, at);
  QCOMPARE(spy.count(), 1);
  QCOMPARE(spy.front().front().value<quint64>(), quint64{4});
  QCOMPARE(view.selectedRobot(), quint64{4});
  // Now centred on 4: its own family (1, 2 up; 7 down).
  QCOMPARE(nodeSet(view), (std::set<quint64>{1, 2, 4, 7}));

  // A click on empty space selects nothing.
  QTest::mouseClick(view.graphicsView()->viewport(), Qt::LeftButton, {}, QPoint(2, 2));
  QCOMPARE(spy.count(), 1);

  if (qEnvironmentVariableIsSet("RECOLAB_SCREENSHOT_DIR")) {
    // A larger genealogy for the documentation screenshot: 6 generations of 8, two parents now and then.
    std::vector<evolution::StoredRobot> big;
    std::uint64_t id = 1;
    for (int g = 0; g < 6; ++g)
      for (int i = 0; i < 8; ++i, ++id) {
        std::vector<std::uint64_t> parents;
        if (g > 0) {
          parents.push_back(id - 8 - static_cast<std::uint64_t>(i % 3));
          if (i % 4 == 0) parents.push_back(id - 8 + 1);
        }
        big.push_back(stored(id, g, parents, 0.1 * g + 0.02 * i));
      }
    view.setRobots(big);
    std::vector<evolution::GenerationStats> stats(6);
    for (int g = 0; g < 6; ++g) {
      stats[static_cast<std::size_t>(g)].generation = g;
      stats[static_cast<std::size_t>(g)].inbreeding = 1.0 - std::pow(1.0 - 1.0 / 16.0, g);
    }
    view.setStats(stats, {41, 42, 43, 44, 45, 46, 47, 48});
    view.selectRobot(26);
    view.resize(900, 600);
    QTest::qWait(50);
    view.grab().save(qEnvironmentVariable("RECOLAB_SCREENSHOT_DIR") + QStringLiteral("/gui-genealogy.png"));
  }
}

void GenealogyTest::clickSelectsTheClickedRobotNotAnother() {
  // A click redraws the graph around the robot clicked. The id announced must be the one clicked, not what
  // the memory of the node list replaced by the redraw happens to hold ("clicked 214, got 251").
  GenealogyView view;
  view.resize(900, 700);
  const auto robots = bigFamily();
  view.setRobots(robots);
  view.selectRobot(robots.back().robot.provenance.id);
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  QSignalSpy spy(&view, &GenealogyView::robotSelected);
  int clicks = 0;
  for (int round = 0; round < 40; ++round) {
    // A node drawn now, other than the selected one.
    const auto ids = view.nodeIds();
    QVERIFY(ids.size() > 1);
    quint64 target = ids[(static_cast<std::size_t>(round) * 7 + 3) % ids.size()];
    if (target == view.selectedRobot()) target = ids[(static_cast<std::size_t>(round) * 7 + 4) % ids.size()];
    const QPoint at = reveal(view, target);
    QVERIFY(view.graphicsView()->viewport()->rect().contains(at));
    QTest::mouseClick(view.graphicsView()->viewport(), Qt::LeftButton, {}, at);
    ++clicks;
    QCOMPARE(spy.count(), clicks);
    QCOMPARE(spy.last().front().value<quint64>(), target);
    QCOMPARE(view.selectedRobot(), target);
    QCOMPARE(view.selection()->robot(), target);
  }
  QCOMPARE(clicks, 40);
}

void GenealogyTest::sharedSelectionKeepsTableAndGenealogyInAgreement() {
  // One selection, two views: whichever view the user picks a robot in, both show that robot, and a robot
  // the table does not hold (an ancestor) leaves no other row highlighted.
  const auto robots = bigFamily();
  std::vector<evolution::StoredRobot> population(robots.end() - 12, robots.end());  // the last generation
  std::sort(population.begin(), population.end(),
            [](const auto& a, const auto& b) { return a.result.score.fitness > b.result.score.fitness; });
  widgets::RobotSelection selection;  // outlives the views that share it
  QWidget window;
  auto* layout = new QHBoxLayout(&window);
  auto& table = *new widgets::PopulationTable;
  auto& view = *new GenealogyView;
  layout->addWidget(&table);
  layout->addWidget(&view);
  table.setSelection(&selection);
  view.setSelection(&selection);
  table.setPopulation(7, population);
  view.setRobots(robots);
  window.resize(1200, 700);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));

  // Picked in the table (a real click on a row's id cell).
  QTableWidget* t = table.table();
  const QRect cell = t->visualItemRect(t->item(3, 0));
  QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, cell.center());
  const quint64 picked = t->item(3, 0)->data(Qt::DisplayRole).toULongLong();
  QCOMPARE(selection.robot(), picked);
  QCOMPARE(view.selectedRobot(), picked);
  QCOMPARE(highlightedRow(table), picked);

  // Picked in the genealogy: an ancestor, not in the table.
  quint64 ancestor = 0;
  for (quint64 id : view.nodeIds())
    if (id <= 12) ancestor = id;
  QVERIFY(ancestor != 0);
  QTest::mouseClick(view.graphicsView()->viewport(), Qt::LeftButton, {}, reveal(view, ancestor));
  QCOMPARE(selection.robot(), ancestor);
  QCOMPARE(view.selectedRobot(), ancestor);
  QCOMPARE(table.selectedRobot(), quint64{0});
  QCOMPARE(highlightedRow(table), quint64{0});  // not the previous row

  // Picked in the genealogy again: a robot of the population, highlighted in the table too.
  quint64 member = 0;
  for (quint64 id : view.nodeIds())
    if (id > robots.size() - 12) member = id;
  QVERIFY(member != 0);
  QTest::mouseClick(view.graphicsView()->viewport(), Qt::LeftButton, {}, reveal(view, member));
  QCOMPARE(selection.robot(), member);
  QCOMPARE(table.selectedRobot(), member);
  QCOMPARE(highlightedRow(table), member);

  // A new generation keeps the selection in both views.
  table.setPopulation(7, population);
  view.setRobots(robots);
  QCOMPARE(highlightedRow(table), member);
  QCOMPARE(view.selectedRobot(), member);
}

void GenealogyTest::founderStatistics() {
  const auto robots = family();
  // Population {5, 4, 6}: 5 is all founder 1; 4 is half 1, half 2; 6 is all 2 → p = (1/2, 1/2), f_e = 2.
  auto f = widgets::founderStats(robots, {5, 4, 6});
  QCOMPARE(f.distinctFounders, 2);
  QCOMPARE(f.effectiveFounders, 2.0);
  // Population {3, 5}: founder 1 only → f_e = 1.
  f = widgets::founderStats(robots, {3, 5});
  QCOMPARE(f.distinctFounders, 1);
  QCOMPARE(f.effectiveFounders, 1.0);
  // Population {7, 1}: 7 = 1/2·(1/2,1/2) + 1/2·(0,1) = (1/4, 3/4); with 1 = (1, 0): p = (5/8, 3/8),
  // f_e = 1 / (25/64 + 9/64) = 64/34.
  f = widgets::founderStats(robots, {7, 1});
  QCOMPARE(f.distinctFounders, 2);
  QVERIFY(std::abs(f.effectiveFounders - 64.0 / 34.0) < 1e-12);
  QCOMPARE(widgets::founderStats(robots, {}).effectiveFounders, 0.0);

  // The view shows ΔF from the stats and the measured figure.
  GenealogyView view;
  view.setRobots(robots);
  evolution::GenerationStats s;
  s.generation = 2;
  s.inbreeding = 0.0494;
  view.setStats({s}, {5, 4, 6});
  QVERIFY2(view.statsText().contains(QStringLiteral("0.0494")), qPrintable(view.statsText()));
  QVERIFY2(view.statsText().contains(QStringLiteral("f_e = 2.00")), qPrintable(view.statsText()));
}

QTEST_MAIN(GenealogyTest)
#include "genealogy_test.moc"
