// SPDX-License-Identifier: GPL-3.0-or-later
// Genealogy view: the graph drawn is exactly the stored parent links among the selected robot's ancestors
// and descendants; clicking a node selects that robot; founder statistics match hand-computed values.

#include <QGraphicsView>
#include <QSignalSpy>
#include <QtTest>
#include <algorithm>
#include <set>

#include "genealogy_view.hpp"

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

}  // namespace

class GenealogyTest : public QObject {
  Q_OBJECT
 private slots:
  void showsAncestorsAndDescendants();
  void clickingANodeSelectsIt();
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
