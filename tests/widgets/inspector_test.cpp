// SPDX-License-Identifier: GPL-3.0-or-later
// Robot inspector: every body part appears in the tree with its type and orientation, every neuron and
// connection in the brain graph, and the constraint report reflects body::checkBody against the limits.
// Its 3D tab (needs an X display: run under xvfb-run) draws the robot at t = 0, and the Printed parts
// switch (key P) draws its printed pieces and servos instead of the boxes.

#include <QAction>
#include <QGraphicsPathItem>
#include <QGraphicsScene>
#include <QLabel>
#include <QTabWidget>
#include <QTreeWidget>
#include <QtTest>
#include <set>

#include "printed_parts_switch.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/export/cad.hpp"
#include "robot_inspector.hpp"
#include "robot_view_3d.hpp"

using namespace recolab;
using recolab::widgets::PartLook;
using recolab::widgets::RobotInspector;
using recolab::widgets::RobotView3D;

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

// Pixel classes of the 3D view (as in view3d_test): the robot's orange and the printed look's servo slate.
bool isOrange(const QColor& c) {
  return c.red() > 60 && c.green() < 0.75 * c.red() && c.green() > 0.3 * c.red() && c.blue() < 0.35 * c.red();
}
bool isServoSlate(const QColor& c) {
  return c.blue() > 30 && c.red() < 110 && c.blue() > 1.25 * c.red() && c.blue() > 1.15 * c.green();
}
template <class Pred>
int count(const QImage& image, Pred pred) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += pred(image.pixelColor(x, y)) ? 1 : 0;
  return n;
}

int linkCount(const robot::Robot& r) {
  int links = 0;
  for (const auto& p : body::assemble(r.body).parts) links += static_cast<int>(p.geometry.links.size());
  return links;
}

long long printedTriangles(const robot::Robot& r) {
  exporter::CadOptions cad;
  cad.openScadBars = false;
  long long n = 0;
  for (const auto& piece : exporter::printedPieces(r.body, cad))
    n += static_cast<long long>(piece.mesh.triangles.size());
  return n;
}

}  // namespace

class InspectorTest : public QObject {
  Q_OBJECT
 private slots:
  void listsEveryPartAndNeuron();
  void randomRobotsToo();
  void reportsConstraintViolations();
  void showsTheRobotIn3DWithPrintedParts();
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

void InspectorTest::showsTheRobotIn3DWithPrintedParts() {
  const robot::Robot spider = example("spider.json");
  RobotInspector inspector;
  inspector.resize(640, 720);
  inspector.setRobot(spider, body::BodyConstraints{});
  QTabWidget* tabs = inspector.tabs();
  QCOMPARE(tabs->tabText(2), QStringLiteral("3D"));
  tabs->setCurrentIndex(2);
  inspector.show();
  QVERIFY(QTest::qWaitForWindowExposed(&inspector));
  inspector.activateWindow();  // shortcuts need the active window
  QVERIFY(QTest::qWaitForWindowActive(&inspector));
  RobotView3D* view = inspector.view();
  QVERIFY(view->isVisible());
  // The robot, every link of it, as simulated: boxes, servos in the part's colour.
  QCOMPARE(view->robotCount(), 1);
  QCOMPARE(view->linkCount(0), linkCount(spider));
  QCOMPARE(view->partLook(), PartLook::Boxes);
  const QImage boxes = view->grabFramebuffer();
  const int boxPixels = count(boxes, isOrange);
  QVERIFY2(boxPixels > 2000, qPrintable(QString::number(boxPixels)));  // framed: it fills the view
  QCOMPARE(count(boxes, isServoSlate), 0);

  // The key P switches the same view to the printed parts: every piece drawn once, the servos slate.
  QAction* parts = inspector.printedParts()->action();
  QCOMPARE(parts->shortcut(), QKeySequence(Qt::Key_P));
  view->setFocus();
  QTest::keyClick(view, Qt::Key_P);
  QCOMPARE(view->partLook(), PartLook::PrintedParts);
  QVERIFY(parts->isChecked());
  QCOMPARE(view->pieceTriangles(0), printedTriangles(spider));
  QCOMPARE(view->linkCount(0), linkCount(spider));
  const QImage printed = view->grabFramebuffer();
  QVERIFY2(count(printed, isOrange) > 2000, qPrintable(QString::number(count(printed, isOrange))));
  QVERIFY2(count(printed, isServoSlate) > 200, qPrintable(QString::number(count(printed, isServoSlate))));
  QVERIFY(printed != boxes);
  QVERIFY(!inspector.printedParts()->message()->isVisible());  // every design file was read

  // Another robot selected keeps the switch; P again goes back to boxes.
  const robot::Robot snake = example("snake.json");
  inspector.setRobot(snake, body::BodyConstraints{});
  QCOMPARE(view->robotCount(), 1);
  QCOMPARE(view->partLook(), PartLook::PrintedParts);
  QCOMPARE(view->pieceTriangles(0), printedTriangles(snake));
  QTest::keyClick(view, Qt::Key_P);
  QCOMPARE(view->partLook(), PartLook::Boxes);
  QCOMPARE(view->pieceTriangles(0), 0LL);
  inspector.clear();
  QCOMPARE(view->robotCount(), 0);
}

QTEST_MAIN(InspectorTest)
#include "inspector_test.moc"
