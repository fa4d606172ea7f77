// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The 3D view's test program: its tests of the view and the replay (view3d_test.cpp, which has the
// program's main) and of the printed-parts look and videos (view3d_test_printed_video.cpp).

#include <QObject>

class View3DTest : public QObject {
  Q_OBJECT
 private slots:
  void rendersArenaAndRobotColours();
  void followsRecordedFramesAndDrawsTrails();
  void replaysOnAWorkerThread();
  void replayFramesRobotAtStart();
  void wheelZoomsTowardsCursor();
  void followCameraKeepsRobotInView();
  void followCameraIgnoresGaitSway();
  void loopRestartsPlayback();
  void keysAreListedAndWork();
  void comparisonShowsLegend();
  void printedPartsReplaceBoxesAndKeepThePose();
  void printedPartsNameUnreadableDesigns();
  void measuresPrintedPartsSwitch();
  void recordsVideoReadBackByFfprobe();
  void recordWithoutFfmpegNamesThePackage();
  void measuresFrameRate();
  void screenshot();
};
