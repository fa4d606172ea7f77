// SPDX-License-Identifier: GPL-3.0-or-later
// Robot inspector: every body part appears in the tree with its type and orientation, every neuron and
// connection in the brain graph, and the constraint report reflects body::checkBody against the limits.

#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QTreeWidget>
#include <QtTest>
#include <set>

#include "recolab/common/rng.hpp"
#include "robot_inspector.hpp"

using namespace recolab;
using recolab::widgets::RobotInspector;

namespace {

void collect(QTreeWidgetItem* item, std::vector<QTreeWidgetItem*>& out) {
  out.push_back(item);
  for (int i = 0; i < item->childCount(); ++i) collect(item->child(i), out);
}

std::vector<QTreeWidgetItem*> treeItems(QTreeWidget* tree) {
  std::vector<QTreeWidgetItem*> out;
  for (int i = 0; i < tree->topLevelItemCount(); ++i) collect(tree->topLevelItem(i), out);
  return out;
}

robot::Robot example(const char* name) {
  return robot::loadRobot(std::filesystem::path(RECOLAB_SOURCE_DIR) / "examples" / name);
}

}  // namespace

class InspectorTest : public QObject {
  Q_OBJECT
 private slots:
  void listsEveryPartAndNeuron();
  void randomRobotsToo();
  void reportsConstraintViolations();
};

void InspectorTest::listsEveryPartAndNeuron() {
  const robot::Robot r = example("spider.json");
  RobotInspector inspector;
  inspector.setRobot(r, body::BodyConstraints{});

  // Tree items in pre-order are the body's parts in pre-order, with matching type and orientation.
  const auto items = treeItems(inspector.bodyTree());
  const auto parts = body::preorder(r.body);
  QCOMPARE(items.size(), parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    QCOMPARE(items[i]->text(0), QString::fromStdString(parts[i]->id));
    QCOMPARE(items[i]->text(1),
             QString::fromLatin1(body::partSpec(parts[i]->type).name.data(),
                                 static_cast<int>(body::partSpec(parts[i]->type).name.size())));
    QCOMPARE(items[i]->text(3), QStringLiteral("%1°").arg(parts[i]->orientation * 90));
  }
  // Parent/child structure is kept: the root's children are the core's children.
  QCOMPARE(inspector.bodyTree()->topLevelItem(0)->childCount(),
           static_cast<int>(r.body.root.children.size()));

  QCOMPARE(inspector.neuronItemCount(), static_cast<int>(r.brain.neurons.size()));
  QCOMPARE(inspector.connectionItemCount(), static_cast<int>(r.brain.connections.size()));
  // One path item per connection in the scene, each with a tooltip naming its weight.
  int paths = 0;
  for (QGraphicsItem* item : inspector.brainScene()->items())
    paths += qgraphicsitem_cast<QGraphicsPathItem*>(item) != nullptr;
  QCOMPARE(paths, static_cast<int>(r.brain.connections.size()));

  const body::BodyStats s = body::stats(r.body);
  QVERIFY(inspector.constraintReport().contains(QStringLiteral("Parts: %1 / ∞").arg(s.parts)));
  QVERIFY(inspector.constraintReport().contains(QStringLiteral("Motors: %1 / 8").arg(s.motors)));
  QVERIFY2(inspector.constraintReport().contains(QStringLiteral("Body check: ✓")),
           qPrintable(inspector.constraintReport()));
}

void InspectorTest::randomRobotsToo() {
  Rng rng(7);
  robot::RandomRobotConfig config;
  config.minParts = 12;
  config.maxParts = 15;
  RobotInspector inspector;
  for (int i = 0; i < 3; ++i) {
    const robot::Robot r = robot::randomRobot(rng, config);
    inspector.setRobot(r, config.constraints);
    std::set<QString> ids;
    for (auto* item : treeItems(inspector.bodyTree())) ids.insert(item->text(0));
    std::set<QString> expected;
    for (const auto* node : body::preorder(r.body)) expected.insert(QString::fromStdString(node->id));
    QCOMPARE(ids, expected);
    QCOMPARE(inspector.neuronItemCount(), static_cast<int>(r.brain.neurons.size()));
    QCOMPARE(inspector.connectionItemCount(), static_cast<int>(r.brain.connections.size()));
  }
}

void InspectorTest::reportsConstraintViolations() {
  const robot::Robot r = example("walker17.json");
  body::BodyConstraints tight;
  tight.maxParts = 5;
  tight.maxMotors = 1;
  RobotInspector inspector;
  inspector.setRobot(r, tight);
  const QString report = inspector.constraintReport();
  const auto problem = body::checkBody(r.body, tight);
  QVERIFY(problem.has_value());
  QVERIFY2(report.contains(QString::fromStdString(*problem)), qPrintable(report));
  QVERIFY2(report.contains(QStringLiteral("Parts: %1 / 5  ✗").arg(body::stats(r.body).parts)),
           qPrintable(report));
  QVERIFY(report.contains(QStringLiteral("Body check: ✗")));
  inspector.clear();
  QCOMPARE(inspector.bodyTree()->topLevelItemCount(), 0);
  QCOMPARE(inspector.neuronItemCount(), 0);
}

QTEST_MAIN(InspectorTest)
#include "inspector_test.moc"
