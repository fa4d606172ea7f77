// SPDX-License-Identifier: GPL-3.0-or-later
// 3D view and replay panel (needs an X display: run under xvfb-run). The frames rendered must show the
// arena's and the robot's colours where they belong, follow the recorded link poses, draw trails, and a
// real replay must be computed off the GUI thread. Also measures the replay frame rate (printed, never
// asserted) and, with RECOLAB_SCREENSHOT_DIR set, writes docs screenshots.

#include <Eigen/Geometry>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QtTest>

#include "recolab/body/geometry.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/evolution/evaluate.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"

using namespace recolab;
using recolab::widgets::ReplayPanel;
using recolab::widgets::RobotView3D;

namespace {

constexpr int kWidth = 640, kHeight = 480;

robot::Robot example(const char* name) {
  return robot::loadRobot(std::filesystem::path(RECOLAB_SOURCE_DIR) / "examples" / name);
}

/// A small arena so that the robot covers enough pixels, with one goal beside the start.
arena::Arena smallArena() {
  arena::Arena a;
  a.sizeX = a.sizeY = 1.2;
  a.goals.push_back({"A", 0.35, 0.2, 0.1});
  return a;
}

// Pixel classes by hue, robust to lighting (shading scales a colour, it does not change its ratios).
bool isOrange(const QColor& c) {  // the main robot, (255, 140, 20) lit
  return c.red() > 60 && c.green() < 0.75 * c.red() && c.green() > 0.3 * c.red() && c.blue() < 0.35 * c.red();
}
bool isGoalGreen(const QColor& c) {
  return c.green() > 60 && c.green() > 1.6 * c.red() && c.green() > 1.6 * c.blue();
}
bool isFloorGrey(const QColor& c) {
  return c.red() > 80 && std::abs(c.red() - c.green()) < 12 && c.blue() <= c.red() && c.red() - c.blue() < 25;
}
bool isTrailBlue(const QColor& c) {
  return c.red() < 50 && c.blue() > 100 && c.blue() > c.green();
}  // (0, 114, 178)

struct Census {
  int count = 0;
  double meanX = 0, meanY = 0;
};
template <class Pred>
Census census(const QImage& image, Pred pred) {
  Census c;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (pred(image.pixelColor(x, y))) {
        ++c.count;
        c.meanX += x;
        c.meanY += y;
      }
  if (c.count > 0) {
    c.meanX /= c.count;
    c.meanY /= c.count;
  }
  return c;
}

/// Recorded frames that slide the robot's rest pose along +x by `step` metres per frame (what a
/// simulation's LinkPose frames would contain for a robot gliding sideways), with matching samples.
sim::EvaluationOutcome slidingOutcome(const robot::Robot& r, const arena::Arena& a, int frames, double step) {
  const body::Assembly assembly = body::assemble(r.body);
  const Eigen::Isometry3d place = Eigen::Translation3d(a.start().x, a.start().y, -assembly.minZ()) *
                                  Eigen::AngleAxisd(a.start().yaw, Eigen::Vector3d::UnitZ());
  sim::EvaluationOutcome out;
  for (int k = 0; k < frames; ++k) {
    std::vector<sim::LinkPose> frame;
    for (const auto& part : assembly.parts)
      for (std::size_t l = 0; l < part.geometry.links.size(); ++l) {
        const Eigen::Isometry3d pose = Eigen::Translation3d(step * k, 0, 0) * place * part.pose;
        const Eigen::Quaterniond q(pose.rotation());
        frame.push_back({static_cast<float>(pose.translation().x()),
                         static_cast<float>(pose.translation().y()),
                         static_cast<float>(pose.translation().z()), static_cast<float>(q.w()),
                         static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
      }
    out.recording.frames.push_back(std::move(frame));
    sim::Sample s;
    s.t = 0.04 * (k + 1);
    s.core = {a.start().x + step * k, a.start().y, 0.02, 0.0};
    out.recording.samples.push_back(s);
  }
  out.seconds = 0.04 * frames;
  return out;
}

}  // namespace

class View3DTest : public QObject {
  Q_OBJECT
 private slots:
  void rendersArenaAndRobotColours();
  void followsRecordedFramesAndDrawsTrails();
  void replaysOnAWorkerThread();
  void measuresFrameRate();
  void screenshot();
};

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
  panel.resize(kWidth, kHeight + 80);
  panel.setArena(a);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));

  constexpr int kFrames = 20;
  QSignalSpy ready(&panel, &ReplayPanel::replayReady);
  panel.showOutcome(snake, slidingOutcome(snake, a, kFrames, -0.02));  // towards −x, away from the goal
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
#include "view3d_test.moc"
