// SPDX-License-Identifier: GPL-3.0-or-later
// 3D view and replay panel (needs an X display: run under xvfb-run). The frames rendered must show the
// arena's and the robot's colours where they belong, follow the recorded link poses, draw trails, and a
// real replay must be computed off the GUI thread. The replay frames the robot at the start (not the whole
// arena), follows it, zooms towards the cursor, loops, lists and obeys its keys and shows compared robots in
// a legend. Also measures the replay frame rate (printed, never asserted) and, with RECOLAB_SCREENSHOT_DIR
// set, writes docs screenshots. The printed-parts look and the video recording are tested in
// view3d_test_printed_video.cpp; the tests are one program (view3d_test.hpp).

#include "view3d_test.hpp"

#include <QAction>
#include <QElapsedTimer>
#include <QLabel>
#include <QMenu>
#include <QSignalSpy>
#include <QToolButton>
#include <QtTest>
#include <cmath>

#include "recolab/common/rng.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"
#include "support/view3d.hpp"

using namespace recolab;
using namespace recolab::test;
using recolab::widgets::ReplayPanel;
using recolab::widgets::RobotView3D;

namespace {

robot::Robot withId(robot::Robot r, std::uint64_t id) {
  r.provenance.id = id;
  return r;
}

/// A wheel turn of `notches` (forward > 0) at `position` of `widget`.
void wheel(QWidget* widget, const QPointF& position, double notches) {
  QWheelEvent event(position, widget->mapToGlobal(position), QPoint(),
                    QPoint(0, static_cast<int>(120 * notches)), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(widget, &event);
}

}  // namespace

void View3DTest::rendersArenaAndRobotColours() {
  RobotView3D view;
  view.resize(kWidth, kHeight);
  view.setArena(smallArena());
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));

  // Arena only: floor and goal, no robot colour.
  QImage image = view.grabFramebuffer();
  QVERIFY(!image.isNull());
  QCOMPARE(image.size(), QSize(kWidth, kHeight) * view.devicePixelRatio());
  const int floor = census(image, isFloorGrey).count, goal = census(image, isGoalGreen).count;
  QVERIFY2(floor > image.width() * image.height() / 10, qPrintable(QString::number(floor)));
  QVERIFY2(goal > 200, qPrintable(QString::number(goal)));
  QCOMPARE(census(image, isOrange).count, 0);

  // With the robot: its colour appears, near the image centre (the start is the arena centre).
  const robot::Robot spider = example("spider.json");
  QCOMPARE(view.addRobot(spider, QColor(255, 140, 20)), 0);
  QCOMPARE(view.linkCount(0), [&] {
    int links = 0;
    for (const auto& p : body::assemble(spider.body).parts)
      links += static_cast<int>(p.geometry.links.size());
    return links;
  }());
  image = view.grabFramebuffer();
  const Census robot = census(image, isOrange);
  QVERIFY2(robot.count > 300, qPrintable(QString::number(robot.count)));
  QVERIFY(std::abs(robot.meanX - image.width() / 2.0) < image.width() / 6.0);
  QVERIFY(std::abs(robot.meanY - image.height() / 2.0) < image.height() / 4.0);
  // The goal lies to the right of the start (+x) and is still visible.
  const Census goalPixels = census(image, isGoalGreen);
  QVERIFY(goalPixels.meanX > robot.meanX);

  // A frame of the wrong size is refused.
  QVERIFY(!view.setLinkPoses(0, std::vector<sim::LinkPose>(3)));
  view.clearRobots();
  QCOMPARE(census(view.grabFramebuffer(), isOrange).count, 0);
}

void View3DTest::followsRecordedFramesAndDrawsTrails() {
  const arena::Arena a = smallArena();
  const robot::Robot snake = example("snake.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));

  constexpr int kFrames = 20;
  QSignalSpy ready(&panel, &ReplayPanel::replayReady);
  panel.setFollow(false);  // a fixed camera over the whole arena: the robots move in the picture
  panel.showOutcome(snake, slidingOutcome(snake, a, kFrames, -0.02));  // towards −x, away from the goal
  panel.view()->homeCamera();
  QCOMPARE(ready.count(), 1);
  QCOMPARE(panel.frameCount(), kFrames);

  panel.seek(0);
  const Census start = census(panel.view()->grabFramebuffer(), isOrange);
  panel.seek(kFrames - 1);
  const Census end = census(panel.view()->grabFramebuffer(), isOrange);
  QVERIFY(start.count > 100);
  QVERIFY(end.count > 100);
  // 0.38 m to the left: the robot's pixels moved left in the image.
  QVERIFY2(end.meanX < start.meanX - 20,
           qPrintable(QStringLiteral("%1 -> %2").arg(start.meanX).arg(end.meanX)));
  QCOMPARE(panel.currentFrame(), kFrames - 1);

  // A comparison robot with its own colour and trail, sliding the other way.
  const robot::Robot spider = example("spider.json");
  panel.addComparisonOutcome(spider, slidingOutcome(spider, a, kFrames, 0.02));
  panel.seek(0);
  const int trailAtStart = census(panel.view()->grabFramebuffer(), isTrailBlue).count;
  panel.seek(kFrames - 1);
  const Census trail = census(panel.view()->grabFramebuffer(), isTrailBlue);
  QVERIFY2(trail.count > trailAtStart,
           qPrintable(QStringLiteral("%1 -> %2").arg(trailAtStart).arg(trail.count)));
  QCOMPARE(panel.view()->robotCount(), 2);

  // Playing advances the frame with time; pause stops it.
  panel.seek(0);
  panel.setSpeed(8.0);
  panel.play();
  QTRY_VERIFY_WITH_TIMEOUT(panel.currentFrame() > 0, 5000);
  panel.pause();
  const int paused = panel.currentFrame();
  QTest::qWait(100);
  QCOMPARE(panel.currentFrame(), paused);
  panel.clearComparisons();
  QCOMPARE(panel.view()->robotCount(), 1);
}

void View3DTest::replaysOnAWorkerThread() {
  evolution::Experiment e;
  e.sim.seconds = 1.0;
  const robot::Robot spider = example("spider.json");
  ReplayPanel panel;
  QSignalSpy ready(&panel, &ReplayPanel::replayReady);
  QSignalSpy failed(&panel, &ReplayPanel::replayFailed);
  panel.replay(e, spider, 42);
  // replay() returns at once: the result arrives later through the event loop.
  QVERIFY(panel.isBusy());
  QVERIFY(!panel.isReady());
  QVERIFY(ready.wait(120000) || !failed.isEmpty());
  QVERIFY2(failed.isEmpty(), failed.isEmpty() ? "" : qPrintable(failed.front().front().toString()));
  QVERIFY(!panel.isBusy());
  const sim::Recording& rec = panel.recording();
  QVERIFY(!rec.frames.empty());
  QCOMPARE(rec.frames.size(), rec.samples.size());
  QCOMPARE(static_cast<int>(rec.frames.front().size()), panel.view()->linkCount(0));
  // The same replay computed here gives the same recording (it is a pure function of its inputs).
  const sim::EvaluationOutcome direct = evolution::replayRobot(e, spider, 42, true);
  QCOMPARE(direct.recording.frames.size(), rec.frames.size());
  QCOMPARE(direct.recording.samples.back().core.x, rec.samples.back().core.x);
}

void View3DTest::replayFramesRobotAtStart() {
  // In a 4 m arena the whole arena would leave the robot a few pixels tall: the replay frames the robot.
  const arena::Arena a = fourMetreArena();
  const robot::Robot spider = example("spider.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  // The arena alone (what the view showed before the replay): the robot would be tiny.
  panel.view()->addRobot(spider, ReplayPanel::robotColour(0));
  const Census before = census(panel.view()->grabFramebuffer(), isOrange);
  panel.showOutcome(spider, slidingOutcome(spider, a, 10, 0.0));
  const QImage image = panel.view()->grabFramebuffer();
  const Census robot = census(image, isOrange);
  const QString text = QStringLiteral("robot %1 px tall (%2 px) at start, %3 px tall over the whole arena")
                           .arg(robot.height())
                           .arg(robot.count)
                           .arg(before.height());
  qInfo("%s", qPrintable(text));
  QVERIFY2(robot.height() >= image.height() / 4, qPrintable(text));       // a useful part of the view
  QVERIFY2(robot.height() <= image.height() * 9 / 10, qPrintable(text));  // and all of it in view
  QVERIFY2(robot.height() >= 3 * before.height(), qPrintable(text));
  QVERIFY(std::abs(robot.meanX - image.width() / 2.0) < image.width() / 8.0);
  QVERIFY(std::abs(robot.meanY - image.height() / 2.0) < image.height() / 6.0);
  // Offscreen (what video export renders) at another size: the same picture, scaled.
  const QImage offscreen = panel.view()->renderImage(QSize(320, 180));
  QCOMPARE(offscreen.size(), QSize(320, 180));
  const Census small = census(offscreen, isOrange);
  QVERIFY2(std::abs(small.height() / 180.0 - robot.height() / static_cast<double>(image.height())) < 0.1,
           qPrintable(QStringLiteral("%1 px of 180").arg(small.height())));
  QVERIFY(std::abs(small.meanX - 160.0) < 40.0 && std::abs(small.meanY - 90.0) < 30.0);
}

void View3DTest::wheelZoomsTowardsCursor() {
  RobotView3D view;
  view.resize(kWidth, kHeight);
  view.setArena(smallArena());
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  // The cursor on the goal (0.35, 0.2), right of the view's centre: zooming in keeps the goal under it
  // (zooming towards the centre would push it outwards) and makes it bigger.
  const QPointF cursor = view.project(0.35, 0.2, 0.0);
  QVERIFY(QRectF(0, 0, view.width(), view.height()).contains(cursor));
  QVERIFY(cursor.x() > view.width() / 2.0 + 40);
  double x = 0, y = 0;
  QVERIFY(view.floorPointAt(cursor, &x, &y));
  QVERIFY(std::abs(x - 0.35) < 1e-3 && std::abs(y - 0.2) < 1e-3);
  const double distance = view.cameraDistance();
  const qreal r = view.devicePixelRatio();
  const Census goalBefore = census(view.grabFramebuffer(), isGoalGreen);
  wheel(&view, cursor, 2.0);  // two notches forward: zoom in
  QVERIFY2(view.cameraDistance() < 0.8 * distance, qPrintable(QString::number(view.cameraDistance())));
  const QPointF after = view.project(0.35, 0.2, 0.0);
  QVERIFY2(
      std::hypot(after.x() - cursor.x(), after.y() - cursor.y()) < 1.0,
      qPrintable(
          QStringLiteral("%1,%2 -> %3,%4").arg(cursor.x()).arg(cursor.y()).arg(after.x()).arg(after.y())));
  const Census goalAfter = census(view.grabFramebuffer(), isGoalGreen);
  QVERIFY2(goalAfter.count > 1.5 * goalBefore.count,
           qPrintable(QStringLiteral("%1 -> %2 px").arg(goalBefore.count).arg(goalAfter.count)));
  // The goal's pixels are still centred on the cursor (the disc's centre stays put).
  QVERIFY2(std::abs(goalAfter.meanX - cursor.x() * r) < 4 * r &&
               std::abs(goalAfter.meanY - cursor.y() * r) < 6 * r,
           qPrintable(QStringLiteral("goal at %1,%2, cursor %3,%4")
                          .arg(goalAfter.meanX)
                          .arg(goalAfter.meanY)
                          .arg(cursor.x() * r)
                          .arg(cursor.y() * r)));
  // Backwards zooms out again, about the same point.
  wheel(&view, cursor, -2.0);
  QVERIFY(std::abs(view.cameraDistance() - distance) < 1e-6 * distance);
  const QPointF back = view.project(0.35, 0.2, 0.0);
  QVERIFY(std::hypot(back.x() - cursor.x(), back.y() - cursor.y()) < 1.0);
}

void View3DTest::followCameraKeepsRobotInView() {
  // The robot glides 1.5 m in a 4 m arena, far more than the framed view is wide.
  const arena::Arena a = fourMetreArena();
  const robot::Robot spider = example("spider.json");
  constexpr int kFrames = 76;
  const sim::EvaluationOutcome outcome = slidingOutcome(spider, a, kFrames, 0.02);
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  panel.showOutcome(spider, outcome);
  QVERIFY(panel.follows());  // on by default
  const Census start = census(panel.view()->grabFramebuffer(), isOrange);
  panel.seek(kFrames - 1);
  const QImage image = panel.view()->grabFramebuffer();
  const Census end = census(image, isOrange);
  QVERIFY2(end.count > start.count / 2,
           qPrintable(QStringLiteral("%1 -> %2 px").arg(start.count).arg(end.count)));
  QVERIFY2(std::abs(end.meanX - image.width() / 2.0) < image.width() / 4.0,
           qPrintable(QString::number(end.meanX)));

  // Without following, the same walk leaves the framed view.
  panel.seek(0);
  panel.setFollow(false);
  QVERIFY(!panel.follows());
  panel.frameRobot();
  panel.seek(kFrames - 1);
  const Census unfollowed = census(panel.view()->grabFramebuffer(), isOrange);
  QVERIFY2(unfollowed.count < start.count / 10, qPrintable(QString::number(unfollowed.count)));
}

void View3DTest::followCameraIgnoresGaitSway() {
  // A gait sways the core sideways (here ±3 cm at 2.5 Hz) while it advances; the camera must glide along
  // the path, not shake with every step.
  const arena::Arena a = fourMetreArena();
  const robot::Robot spider = example("spider.json");
  constexpr int kFrames = 100;  // 4 s at 25 Hz
  sim::EvaluationOutcome outcome = slidingOutcome(spider, a, kFrames, 0.01);
  for (auto& s : outcome.recording.samples) s.core.y += 0.03 * std::sin(2.0 * M_PI * 2.5 * s.t);
  ReplayPanel panel;
  RobotView3D& view = *panel.view();
  QVERIFY(showPanel(panel, a));
  panel.showOutcome(spider, outcome);
  // The floor point at the view's centre is where the camera looks.
  const QPointF centre(view.width() / 2.0, view.height() / 2.0);
  double minY = 1e9, maxY = -1e9, lastX = -1e9;
  for (int f = 20; f < kFrames - 20; ++f) {  // away from the ends, where the average window is cut
    panel.seek(f);
    double x = 0, y = 0;
    QVERIFY(view.floorPointAt(centre, &x, &y));
    minY = std::min(minY, y);
    maxY = std::max(maxY, y);
    QVERIFY2(x >= lastX - 1e-9,
             qPrintable(QStringLiteral("frame %1: camera went back %2 -> %3").arg(f).arg(lastX).arg(x)));
    lastX = x;
  }
  // 6 cm of sway in the robot; at most a quarter of that in the camera.
  QVERIFY2(maxY - minY < 0.015, qPrintable(QStringLiteral("camera sway %1 m").arg(maxY - minY)));
}

void View3DTest::loopRestartsPlayback() {
  const arena::Arena a = smallArena();
  const robot::Robot snake = example("snake.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  constexpr int kFrames = 10;  // 0.4 s: 50 ms at 8×
  panel.showOutcome(snake, slidingOutcome(snake, a, kFrames, 0.01));
  panel.setSpeed(8.0);
  QVERIFY(!panel.loops());  // off by default
  panel.setLoop(true);
  QSignalSpy looped(&panel, &ReplayPanel::looped);
  QList<int> shown;
  connect(&panel, &ReplayPanel::frameChanged, &panel, [&shown](int f) { shown << f; });
  panel.play();
  QTRY_VERIFY_WITH_TIMEOUT(looped.count() >= 2, 5000);
  QVERIFY(panel.isPlaying());
  // Each pass reached the last frame before starting again at the first.
  int restart = 1;
  while (restart < shown.size() && !(shown[restart] == 0 && shown[restart - 1] != 0)) ++restart;
  QVERIFY(restart < shown.size());
  QCOMPARE(shown[restart - 1], kFrames - 1);
  // Without loop the playback stops at the end.
  panel.setLoop(false);
  QTRY_VERIFY_WITH_TIMEOUT(!panel.isPlaying(), 5000);
  QCOMPARE(panel.currentFrame(), kFrames - 1);
}

void View3DTest::keysAreListedAndWork() {
  const arena::Arena a = smallArena();
  const robot::Robot snake = example("snake.json");
  ReplayPanel panel;
  panel.resize(kWidth, kHeight + 80);
  panel.setArena(a);
  panel.show();
  panel.activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(&panel));
  panel.showOutcome(snake, slidingOutcome(snake, a, 20, 0.01));
  // Every command has a key, and the Keys button lists them all (its menu holds the same actions).
  const QList<QAction*> actions = panel.keyActions();
  QVERIFY(actions.size() >= 10);
  QToolButton* keysButton = nullptr;
  for (auto* b : panel.findChildren<QToolButton*>())
    if (b->text() == QStringLiteral("Keys")) keysButton = b;
  QVERIFY(keysButton && keysButton->menu());
  for (const QAction* action : actions) {
    QVERIFY2(!action->shortcut().isEmpty(), qPrintable(action->text()));
    QVERIFY(keysButton->menu()->actions().contains(const_cast<QAction*>(action)));
    QVERIFY(panel.keysHelp().contains(action->text()));
  }
  QVERIFY(panel.keysHelp().contains(QStringLiteral("Wheel")));
  // The keys act while the 3D view has the focus.
  panel.view()->setFocus();
  QTest::keyClick(panel.view(), Qt::Key_F);
  QVERIFY(!panel.follows());
  QTest::keyClick(panel.view(), Qt::Key_F);
  QVERIFY(panel.follows());
  QTest::keyClick(panel.view(), Qt::Key_L);
  QVERIFY(panel.loops());
  QTest::keyClick(panel.view(), Qt::Key_Right);
  QTest::keyClick(panel.view(), Qt::Key_Right);
  QCOMPARE(panel.currentFrame(), 2);
  QTest::keyClick(panel.view(), Qt::Key_End);
  QCOMPARE(panel.currentFrame(), 19);
  QTest::keyClick(panel.view(), Qt::Key_Home);
  QCOMPARE(panel.currentFrame(), 0);
  const double distance = panel.view()->cameraDistance();
  QTest::keyClick(panel.view(), Qt::Key_Plus);
  QVERIFY(panel.view()->cameraDistance() < distance);
  QTest::keyClick(panel.view(), Qt::Key_Space);
  QVERIFY(panel.isPlaying());
  QTest::keyClick(panel.view(), Qt::Key_Space);
  QVERIFY(!panel.isPlaying());
}

void View3DTest::comparisonShowsLegend() {
  const arena::Arena a = smallArena();
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  const robot::Robot main = withId(example("snake.json"), 214);
  const robot::Robot first = withId(example("spider.json"), 85), second = withId(example("spider.json"), 149);
  panel.showOutcome(main, slidingOutcome(main, a, 10, -0.01));
  QCOMPARE(panel.comparisonCount(), 0);
  QSignalSpy changed(&panel, &ReplayPanel::comparisonsChanged);
  panel.addComparisonOutcome(first, slidingOutcome(first, a, 10, 0.015));
  sim::EvaluationOutcome behind = slidingOutcome(second, a, 10, 0.0);
  for (auto& frame : behind.recording.frames)  // 0.3 m further along +y, so the two do not overlap
    for (auto& l : frame) l.py += 0.3f;
  panel.addComparisonOutcome(second, behind);
  QCOMPARE(changed.count(), 2);
  QCOMPARE(panel.legendEntries(), (QStringList{"Robot 214", "Robot 85", "Robot 149"}));
  QCOMPARE(panel.comparedRobots(), (std::vector<std::uint64_t>{85, 149}));
  // Each robot in its own colour, named in the legend beside a swatch of that colour.
  QCOMPARE(panel.legendColour(0), ReplayPanel::robotColour(0));
  QCOMPARE(panel.legendColour(1), ReplayPanel::robotColour(1));
  QCOMPARE(panel.legendColour(2), ReplayPanel::robotColour(2));
  QStringList labels;
  for (const QLabel* l : panel.findChildren<QLabel*>())
    if (l->isVisible() && l->text().contains(QStringLiteral("Robot 85"))) labels << l->text();
  QCOMPARE(labels.size(), 1);
  QVERIFY2(labels.front().contains(ReplayPanel::robotColour(1).name()), qPrintable(labels.front()));
  panel.seek(5);
  QImage image = panel.view()->grabFramebuffer();
  QVERIFY(census(image, isOrange).count > 100);
  QVERIFY(census(image, isTrailBlue).count > 100);
  QVERIFY(census(image, isPink).count > 100);
  // The same robot is not added twice.
  panel.addComparisonOutcome(first, slidingOutcome(first, a, 10, 0.015));
  QCOMPARE(panel.comparisonCount(), 2);

  // The × beside robot 85 removes it: its colour leaves the view, robot 149 keeps its colour.
  QToolButton* remove = nullptr;
  for (auto* b : panel.findChildren<QToolButton*>())
    if (b->isVisible() && b->toolTip().contains(QStringLiteral("Robot 85"))) remove = b;
  QVERIFY(remove);
  QTest::mouseClick(remove, Qt::LeftButton);
  QCOMPARE(panel.legendEntries(), (QStringList{"Robot 214", "Robot 149"}));
  QCOMPARE(panel.legendColour(1), ReplayPanel::robotColour(2));
  image = panel.view()->grabFramebuffer();
  QCOMPARE(census(image, isTrailBlue).count, 0);
  QVERIFY(census(image, isPink).count > 100);
  // A new comparison takes the free colour.
  panel.addComparisonOutcome(first, slidingOutcome(first, a, 10, 0.015));
  QCOMPARE(panel.legendColour(2), ReplayPanel::robotColour(1));
  // A new main robot keeps the comparisons; clearing removes them and the legend.
  panel.showOutcome(withId(example("snake.json"), 7), slidingOutcome(main, a, 10, -0.01));
  QCOMPARE(panel.legendEntries(), (QStringList{"Robot 7", "Robot 149", "Robot 85"}));
  panel.clearComparisons();
  QCOMPARE(panel.comparisonCount(), 0);
  QCOMPARE(panel.view()->robotCount(), 1);
}

void View3DTest::measuresFrameRate() {
  // A 15-part robot at 800×600. Two figures, printed, never asserted (speed targets live in benchmarks):
  // - playback: what the user sees, play() at 1× over a 25 Hz recording (the view blends between recorded
  //   frames, so every timer tick is a new picture; the timer is 16 ms, so about 62 fps is the ceiling);
  // - capacity: the 3D view alone posed and presented as fast as the event loop allows.
  Rng rng(15);
  robot::RandomRobotConfig config;
  config.minParts = config.maxParts = 15;
  const robot::Robot r = robot::randomRobot(rng, config);
  const arena::Arena a = smallArena();
  ReplayPanel panel;
  panel.resize(800, 680);
  panel.setArena(a);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  constexpr int kFrames = 75;  // 3 s recorded at 25 Hz
  const sim::EvaluationOutcome outcome = slidingOutcome(r, a, kFrames, 0.002);
  panel.showOutcome(r, outcome);
  QCoreApplication::processEvents();

  long long before = panel.view()->framesRendered();
  double paintBefore = panel.view()->paintSeconds();
  QElapsedTimer clock;
  clock.start();
  panel.play();
  while (panel.isPlaying() && clock.elapsed() < 20000)
    QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
  const double playSeconds = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
  const long long played = panel.view()->framesRendered() - before;
  const double playPaint = panel.view()->paintSeconds() - paintBefore;
  QVERIFY(!panel.isPlaying());
  QCOMPARE(panel.currentFrame(), kFrames - 1);
  QVERIFY(played > 0);

  before = panel.view()->framesRendered();
  paintBefore = panel.view()->paintSeconds();
  clock.restart();
  for (int k = 0; k < kFrames; ++k) {
    const long long drawn = panel.view()->framesRendered();
    QVERIFY(panel.view()->setLinkPoses(0, outcome.recording.frames[static_cast<std::size_t>(k)]));
    QElapsedTimer guard;
    guard.start();
    while (panel.view()->framesRendered() == drawn && guard.elapsed() < 5000)
      QCoreApplication::processEvents();
  }
  const double seconds = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
  const long long rendered = panel.view()->framesRendered() - before;
  QVERIFY(rendered >= kFrames);
  const double paint = panel.view()->paintSeconds() - paintBefore;
  qInfo(
      "3D replay: %d-part robot, %d links, 800x600, %s: playback %lld frames in %.2f s = %.1f fps presented "
      "(%d recorded frames; paintGL %.2f ms/frame); capacity %.1f fps presented (paintGL alone %.2f "
      "ms/frame)",
      body::stats(r.body).parts, panel.view()->linkCount(0), qPrintable(QGuiApplication::platformName()),
      played, playSeconds, static_cast<double>(played) / playSeconds, kFrames,
      1000.0 * playPaint / static_cast<double>(played), static_cast<double>(rendered) / seconds,
      1000.0 * paint / static_cast<double>(rendered));
}

void View3DTest::screenshot() {
  if (!qEnvironmentVariableIsSet("RECOLAB_SCREENSHOT_DIR"))
    QSKIP("set RECOLAB_SCREENSHOT_DIR to write docs/gui-3d.png");
  // Thesis Fig. 16 style: three robots' trajectories compared in the obstacle arena.
  evolution::Experiment e;
  e.arena = arena::loadArena(std::filesystem::path(RECOLAB_SOURCE_DIR) / "arenas" / "thesis-obstacles.json");
  e.sim.seconds = 8.0;
  ReplayPanel panel;
  panel.resize(1000, 760);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  QSignalSpy ready(&panel, &ReplayPanel::replayReady);
  QSignalSpy compared(&panel, &ReplayPanel::comparisonReady);
  panel.replay(e, example("spider.json"), 1);
  QVERIFY(ready.wait(120000));
  panel.addComparison(e, example("snake.json"), 1);
  panel.addComparison(e, example("walker17.json"), 1);
  QTRY_COMPARE_WITH_TIMEOUT(compared.count(), 2, 240000);
  panel.seek(panel.frameCount() - 1);
  panel.view()->focusOn(0.0, 0.0, 1.2);
  QTest::qWait(100);
  panel.grab().save(qEnvironmentVariable("RECOLAB_SCREENSHOT_DIR") + QStringLiteral("/gui-3d.png"));
}

QTEST_MAIN(View3DTest)
