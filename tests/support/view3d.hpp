// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared pieces of the 3D view's test (tests/widgets/view3d_test*.cpp): the robots and arenas it replays,
// recorded frames that slide a robot along, and how it reads a rendered frame (pixel classes by hue and
// their census). Needs Qt Test and an X display.

#include <Eigen/Geometry>
#include <QColor>
#include <QImage>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "recolab/arena/arena.hpp"
#include "recolab/body/geometry.hpp"
#include "recolab/robot/robot.hpp"
#include "recolab/sim/simulation.hpp"
#include "replay_panel.hpp"

namespace recolab::test {

inline constexpr int kWidth = 640, kHeight = 480;

inline robot::Robot example(const char* name) {
  return robot::loadRobot(std::filesystem::path(RECOLAB_SOURCE_DIR) / "examples" / name);
}

/// A small arena so that the robot covers enough pixels, with one goal beside the start.
inline arena::Arena smallArena() {
  arena::Arena a;
  a.sizeX = a.sizeY = 1.2;
  a.goals.push_back({"A", 0.35, 0.2, 0.1});
  return a;
}

// Pixel classes by hue, robust to lighting (shading scales a colour, it does not change its ratios).
inline bool isOrange(const QColor& c) {  // the main robot, (255, 140, 20) lit
  return c.red() > 60 && c.green() < 0.75 * c.red() && c.green() > 0.3 * c.red() && c.blue() < 0.35 * c.red();
}
inline bool isGoalGreen(const QColor& c) {
  return c.green() > 60 && c.green() > 1.6 * c.red() && c.green() > 1.6 * c.blue();
}
inline bool isFloorGrey(const QColor& c) {
  return c.red() > 80 && std::abs(c.red() - c.green()) < 12 && c.blue() <= c.red() && c.red() - c.blue() < 25;
}
inline bool isTrailBlue(const QColor& c) {
  return c.red() < 50 && c.blue() > 100 && c.blue() > c.green();
}  // (0, 114, 178)
inline bool isPink(const QColor& c) {  // the second comparison colour, (204, 121, 167) lit
  return c.red() > 60 && c.blue() > 0.6 * c.red() && c.blue() < 0.95 * c.red() &&
         c.green() < 0.75 * c.red() && c.green() < c.blue();
}

inline bool isServoSlate(const QColor& c) {  // the bought servos of the printed-parts look, (51, 56, 77) lit
  return c.blue() > 30 && c.red() < 110 && c.blue() > 1.25 * c.red() && c.blue() > 1.15 * c.green();
}

struct Census {
  int count = 0;
  double meanX = 0, meanY = 0;
  int minY = 1 << 30, maxY = -1;  ///< rows spanned
  int height() const { return count > 0 ? maxY - minY + 1 : 0; }
};
template <class Pred>
inline Census census(const QImage& image, Pred pred) {
  Census c;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (pred(image.pixelColor(x, y))) {
        ++c.count;
        c.meanX += x;
        c.meanY += y;
        c.minY = std::min(c.minY, y);
        c.maxY = std::max(c.maxY, y);
      }
  if (c.count > 0) {
    c.meanX /= c.count;
    c.meanY /= c.count;
  }
  return c;
}

/// Shows `panel` at the tests' size with arena `a`; false if the window never became visible.
inline bool showPanel(widgets::ReplayPanel& panel, const arena::Arena& a) {
  panel.resize(kWidth, kHeight + 80);
  panel.setArena(a);
  panel.show();
  return QTest::qWaitForWindowExposed(&panel);
}

/// Recorded frames that slide the robot's rest pose along +x by `step` metres per frame (what a
/// simulation's LinkPose frames would contain for a robot gliding sideways), with matching samples.
inline sim::EvaluationOutcome slidingOutcome(const robot::Robot& r, const arena::Arena& a, int frames,
                                             double step) {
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

/// The 4 m arena of the default experiment, one goal.
inline arena::Arena fourMetreArena() {
  arena::Arena a;
  a.sizeX = a.sizeY = 4.0;
  a.goals.push_back({"A", 1.0, 0.5, 0.15});
  return a;
}

}  // namespace recolab::test
