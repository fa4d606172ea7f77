// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view's printed-parts look and its videos (part of view3d_test, view3d_test.hpp; needs an X
// display): RoboGen's printed pieces replace the boxes in the same pose, an unreadable design is named and
// drawn as boxes, the switch's cost is measured (printed, never asserted); replays are recorded as videos
// that ffprobe reads back with the right frame count and size, and without ffmpeg the package is named.

#include <QAction>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "recolab/body/geometry.hpp"
#include "recolab/common/rng.hpp"
#include "recolab/export/cad.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"
#include "support/view3d.hpp"
#include "video_encoder.hpp"
#include "view3d_test.hpp"

using namespace recolab;
using namespace recolab::test;
using recolab::widgets::PartLook;
using recolab::widgets::ReplayPanel;
using recolab::widgets::RobotView3D;
using recolab::widgets::VideoEncoder;
using recolab::widgets::VideoOptions;

namespace {

/// ffprobe's answer about a video's first stream: "width,height,frames" (frames counted by decoding).
QString probe(const QString& file) {
  QProcess p;
  p.start(QStringLiteral("ffprobe"),
          {QStringLiteral("-v"), QStringLiteral("error"), QStringLiteral("-count_frames"),
           QStringLiteral("-select_streams"), QStringLiteral("v:0"), QStringLiteral("-show_entries"),
           QStringLiteral("stream=width,height,nb_read_frames"), QStringLiteral("-of"),
           QStringLiteral("csv=p=0"), file});
  if (!p.waitForFinished(30000) || p.exitCode() != 0)
    return QStringLiteral("ffprobe failed: ") + p.readAllStandardError();
  return QString::fromLatin1(p.readAllStandardOutput()).trimmed();
}

}  // namespace

void View3DTest::recordsVideoReadBackByFfprobe() {
  QVERIFY2(!VideoEncoder::findFfmpeg().isEmpty(),
           "install the Debian package ffmpeg (packaging/debian-packages.txt)");
  const arena::Arena a = fourMetreArena();
  const robot::Robot spider = example("spider.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  QString error;
  QTemporaryDir dir;
  // No replay yet: nothing to record.
  QVERIFY(!panel.recordVideo(dir.filePath(QStringLiteral("none.mp4")), {}, &error));
  QVERIFY2(error.contains(QStringLiteral("no replay")), qPrintable(error));
  panel.showOutcome(spider, slidingOutcome(spider, a, 50, 0.01));  // 2 s at 25 Hz
  panel.seek(20);
  // 1.5 s of simulated time at 30 fps, 160×120: 45 frames, read back by decoding.
  const QString mp4 = dir.filePath(QStringLiteral("replay.mp4"));
  QList<int> progress;
  VideoOptions options;
  options.size = QSize(160, 120);
  options.seconds = 1.5;
  QElapsedTimer clock;
  clock.start();
  QVERIFY2(panel.recordVideo(mp4, options, &error,
                             [&](int done, int total) {
                               progress << done;
                               return total == 45;
                             }),
           qPrintable(error));
  qInfo("45 frames at 160x120 recorded and encoded in %lld ms", clock.elapsed());
  QCOMPARE(progress.size(), 45);
  QCOMPARE(progress.back(), 45);
  QCOMPARE(probe(mp4), QStringLiteral("160,120,45"));
  QCOMPARE(panel.currentFrame(), 20);  // the frame shown before is shown again
  // GIF too; the seconds are capped at the replay's length (2 s: 20 frames at 10 fps).
  const QString gif = dir.filePath(QStringLiteral("replay.gif"));
  options.seconds = 10.0;
  options.size = QSize(96, 72);
  options.fps = 10;
  QVERIFY2(panel.recordVideo(gif, options, &error), qPrintable(error));
  QCOMPARE(probe(gif), QStringLiteral("96,72,20"));
  // Cancelling removes the partial file.
  const QString cancelled = dir.filePath(QStringLiteral("cancelled.mp4"));
  QVERIFY(!panel.recordVideo(cancelled, options, &error, [](int done, int) { return done < 5; }));
  QVERIFY2(error.contains(QStringLiteral("cancelled")), qPrintable(error));
  QVERIFY(!QFileInfo::exists(cancelled));
  // Bad names and sizes are refused before anything is written.
  QVERIFY(!panel.recordVideo(dir.filePath(QStringLiteral("replay.avi")), options, &error));
  QVERIFY2(error.contains(QStringLiteral(".mp4, .webm or .gif")), qPrintable(error));
  options.size = QSize(161, 120);
  QVERIFY(!panel.recordVideo(mp4 + QStringLiteral(".webm"), options, &error));
  QVERIFY2(error.contains(QStringLiteral("even")), qPrintable(error));
}

void View3DTest::recordWithoutFfmpegNamesThePackage() {
  const QByteArray path = qgetenv("PATH");
  QTemporaryDir empty;
  qputenv("PATH", empty.path().toLocal8Bit());
  QString error;
  VideoEncoder encoder;
  const bool started = encoder.start(empty.filePath(QStringLiteral("x.mp4")), QSize(64, 48), 30, &error);
  qputenv("PATH", path);
  QVERIFY(!started);
  QVERIFY2(error.contains(QStringLiteral("'ffmpeg'")) && error.contains(QStringLiteral("package 'ffmpeg'")),
           qPrintable(error));
}

void View3DTest::printedPartsReplaceBoxesAndKeepThePose() {
  const arena::Arena a = smallArena();
  const robot::Robot spider = example("spider.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  panel.setFollow(false);
  constexpr int kFrames = 10;
  panel.showOutcome(spider, slidingOutcome(spider, a, kFrames, 0.03));
  panel.seek(kFrames - 1);  // 0.27 m along +x: a pose that is not the rest pose
  RobotView3D& view = *panel.view();
  QCOMPARE(view.partLook(), PartLook::Boxes);
  QCOMPARE(view.pieceTriangles(0), 0LL);
  const Census boxes = census(view.grabFramebuffer(), isOrange);
  QVERIFY2(boxes.count > 300, qPrintable(QString::number(boxes.count)));
  QCOMPARE(census(view.grabFramebuffer(), isServoSlate).count, 0);  // box servos are the part's colour

  // The key P (listed in the Keys menu) switches to the printed parts.
  QAction* parts = nullptr;
  for (QAction* action : panel.keyActions())
    if (action->text() == QStringLiteral("Printed parts")) parts = action;
  QVERIFY(parts);
  QCOMPARE(parts->shortcut(), QKeySequence(Qt::Key_P));
  parts->trigger();
  QCOMPARE(view.partLook(), PartLook::PrintedParts);
  // Every printed piece of every part is drawn once: as many triangles as the exporter's pieces have.
  exporter::CadOptions cad;
  cad.openScadBars = false;  // the view's bars are ReCoLab's generated bar
  long long expected = 0;
  for (const auto& piece : exporter::printedPieces(spider.body, cad))
    expected += static_cast<long long>(piece.mesh.triangles.size());
  QVERIFY(expected > 1000);  // RoboGen's designs, not boxes
  QCOMPARE(view.pieceTriangles(0), expected);
  int links = 0;
  for (const auto& p : body::assemble(spider.body).parts) links += static_cast<int>(p.geometry.links.size());
  QCOMPARE(view.linkCount(0), links);  // the same links, so recorded frames still fit
  const QImage printed = view.grabFramebuffer();
  const Census real = census(printed, isOrange);
  QVERIFY2(real.count > 300, qPrintable(QString::number(real.count)));
  // Same pose: RoboGen's designs cover the simulated boxes within a few millimetres, so the robot's
  // picture stays where it was. (Its centroid moves a little: the bricks' lattice shows the floor through
  // it. The robot spans about 120 px here; 0.27 m of sliding moves it by about 90 px.)
  QVERIFY2(std::abs(real.meanX - boxes.meanX) < 10 && std::abs(real.meanY - boxes.meanY) < 10,
           qPrintable(QStringLiteral("(%1, %2) -> (%3, %4)")
                          .arg(boxes.meanX)
                          .arg(boxes.meanY)
                          .arg(real.meanX)
                          .arg(real.meanY)));
  // The servos are bought parts, drawn in their own colour.
  QVERIFY2(census(printed, isServoSlate).count > 30,
           qPrintable(QString::number(census(printed, isServoSlate).count)));
  // Playback poses the new nodes too.
  panel.seek(0);
  const Census atStart = census(view.grabFramebuffer(), isOrange);
  QVERIFY2(atStart.meanX < real.meanX - 20,
           qPrintable(QStringLiteral("%1 -> %2").arg(real.meanX).arg(atStart.meanX)));
  // And back to boxes.
  parts->trigger();
  QCOMPARE(view.partLook(), PartLook::Boxes);
  QCOMPARE(view.pieceTriangles(0), 0LL);
}

void View3DTest::printedPartsNameUnreadableDesigns() {
  // RoboGen's active hinge frame replaced by a file Assimp cannot read (found first: $RECOLAB_DATA_DIR).
  QTemporaryDir data;
  QVERIFY(data.isValid());
  const QString parts = data.filePath(QStringLiteral("resources/robogen-parts"));
  QVERIFY(QDir().mkpath(parts));
  {
    QFile broken(parts + QStringLiteral("/ActiveHinge_Frame.stl"));
    QVERIFY(broken.open(QIODevice::WriteOnly));
    broken.write("not a mesh\n");
  }
  qputenv("RECOLAB_DATA_DIR", data.path().toLocal8Bit());
  const arena::Arena a = smallArena();
  const robot::Robot spider = example("spider.json");
  ReplayPanel panel;
  QVERIFY(showPanel(panel, a));
  panel.showOutcome(spider, slidingOutcome(spider, a, 5, 0.01));
  QCOMPARE(panel.printedPartsMessage(), QString());
  panel.setPrintedParts(true);
  qunsetenv("RECOLAB_DATA_DIR");
  RobotView3D& view = *panel.view();
  QStringList hinges;
  for (const body::BodyNode* n : body::preorder(spider.body))
    if (n->type == body::PartType::ActiveHinge) hinges << QString::fromStdString(n->id);
  QVERIFY(hinges.size() > 1);
  // One line for the one unreadable file, naming every part it stops, the file and why.
  const QStringList problems = view.partLookProblems();
  QCOMPARE(problems.size(), 1);
  const QString message = panel.printedPartsMessage();
  QCOMPARE(message, problems.front());
  for (const QString& id : hinges)
    QVERIFY2(message.contains(id + QStringLiteral(" (active_hinge)")), qPrintable(message));
  QVERIFY2(message.contains(QStringLiteral("drawn as boxes")), qPrintable(message));
  QVERIFY2(message.contains(parts + QStringLiteral("/ActiveHinge_Frame.stl: cannot read mesh")),
           qPrintable(message));
  // The other parts are still their printed pieces.
  QVERIFY(view.pieceTriangles(0) > 1000);
  // With the shipped file found again, the next switch draws every part printed and the message goes.
  panel.setPrintedParts(false);
  panel.setPrintedParts(true);
  QCOMPARE(view.partLookProblems(), QStringList());
  QCOMPARE(panel.printedPartsMessage(), QString());
}

void View3DTest::measuresPrintedPartsSwitch() {
  // A 20-part robot at 800×600: how long the Printed parts switch keeps the GUI thread (setPartLook) and
  // until the next frame is presented, for the first switch and for later ones. Printed, never asserted.
  Rng rng(20);
  robot::RandomRobotConfig config;
  config.minParts = config.maxParts = 20;
  const robot::Robot r = robot::randomRobot(rng, config);
  RobotView3D view;
  view.resize(800, 600);
  view.setArena(smallArena());
  view.addRobot(r, ReplayPanel::robotColour(0));
  view.show();
  QVERIFY(QTest::qWaitForWindowExposed(&view));
  QCoreApplication::processEvents();
  auto timeSwitch = [&view](PartLook look, double* callMs) {
    QElapsedTimer clock;
    clock.start();
    const long long drawn = view.framesRendered();
    view.setPartLook(look);
    *callMs = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    while (view.framesRendered() == drawn && clock.elapsed() < 10000) QCoreApplication::processEvents();
    return static_cast<double>(clock.nsecsElapsed()) * 1e-6;
  };
  QStringList lines;
  for (int k = 0; k < 3; ++k) {
    double call = 0.0;
    const double printed = timeSwitch(PartLook::PrintedParts, &call);
    QVERIFY(view.pieceTriangles(0) > 0);
    double boxesCall = 0.0;
    const double boxes = timeSwitch(PartLook::Boxes, &boxesCall);
    lines << QStringLiteral("switch %1: printed parts %2 ms (setPartLook %3 ms), boxes %4 ms (%5 ms)")
                 .arg(k + 1)
                 .arg(printed, 0, 'f', 1)
                 .arg(call, 0, 'f', 1)
                 .arg(boxes, 0, 'f', 1)
                 .arg(boxesCall, 0, 'f', 1);
  }
  view.setPartLook(PartLook::PrintedParts);
  // Of setPartLook's time, making the printed pieces (design meshes already read) takes this much, most
  // of it meshing the parametric bars (ReCoLab's generated bar).
  exporter::DesignMeshCache cache;
  exporter::CadOptions cad;
  cad.openScadBars = false;
  cad.designCache = &cache;
  exporter::printedPieces(r.body, cad);
  double piecesMs = 0.0, barsMs = 0.0;
  for (const body::BodyNode* n : body::preorder(r.body)) {
    QElapsedTimer clock;
    clock.start();
    exporter::printedPieces(*n, cad);
    const double ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    piecesMs += ms;
    if (n->type == body::PartType::ParametricJoint) barsMs += ms;
  }
  lines << QStringLiteral("printed pieces from cached design meshes: %1 ms, of which parametric bars %2 ms")
               .arg(piecesMs, 0, 'f', 1)
               .arg(barsMs, 0, 'f', 1);
  qInfo("Printed parts switch: %d-part robot, %d links, %lld printed triangles, 800x600, %s:\n  %s",
        body::stats(r.body).parts, view.linkCount(0), view.pieceTriangles(0),
        qPrintable(QGuiApplication::platformName()), qPrintable(lines.join(QStringLiteral("\n  "))));
}
