// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Replay of a robot's evaluation in 3D: the RobotView3D plus play/pause, speed and a scrub bar, a
/// trajectory trail, and comparison of several robots' trajectories in one arena (thesis Fig. 16).
/// The replay itself (evolution::replayRobot with frames) runs on a worker thread; the result comes back
/// to the GUI thread as an immutable value.

#include <QColor>
#include <QElapsedTimer>
#include <QWidget>
#include <cstdint>
#include <vector>

#include "recolab/evolution/evaluate.hpp"
#include "recolab/evolution/experiment.hpp"

class QComboBox;
class QLabel;
class QSlider;
class QTimer;
class QToolButton;

namespace recolab::widgets {

class RobotView3D;

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(QWidget* parent = nullptr);
  ~ReplayPanel() override;

  void setArena(const arena::Arena& arena);
  /// Replays `robot` in `experiment` (its arena, seed handling and trial) on a worker thread; replaces any
  /// robot shown. Emits replayReady() (or replayFailed()) on the GUI thread when done.
  void replay(const evolution::Experiment& experiment, const robot::Robot& robot, std::uint64_t runSeed);
  /// Adds another robot's trajectory to compare (own colour), computed on a worker thread too.
  void addComparison(const evolution::Experiment& experiment, const robot::Robot& robot,
                     std::uint64_t runSeed);
  /// Shows an already computed outcome (e.g. from a test or a saved recording), as replay() would.
  void showOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  void addComparisonOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  void clearComparisons();

  /// The main robot's recording (empty until replayReady()).
  const sim::Recording& recording() const;
  const robot::Robot& robot() const;
  bool isReady() const { return !entries_.empty(); }
  bool isBusy() const { return pending_ > 0; }
  int frameCount() const;
  int currentFrame() const { return frame_; }
  double speed() const { return speed_; }
  bool isPlaying() const;
  RobotView3D* view() const { return view_; }
  /// Colour of robot `i` (0 = the main robot, then comparisons in order).
  static QColor robotColour(int i);

 public slots:
  void play();
  void pause();
  void setSpeed(double factor);
  void seek(int frame);

 signals:
  void replayReady();
  void replayFailed(const QString& reason);
  void comparisonReady(int index);
  void frameChanged(int frame);

 private:
  struct Entry {
    robot::Robot robot;
    sim::EvaluationOutcome outcome;
  };
  void startWorker(const evolution::Experiment& experiment, const robot::Robot& robot, std::uint64_t runSeed,
                   bool comparison);
  void finished(std::uint64_t ticket, bool comparison, const robot::Robot& robot,
                const sim::EvaluationOutcome& outcome, const QString& error);
  void addEntry(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  void rebuildView();
  void tick();
  /// Poses frame `frame`. The slider and time label follow at once when `controlsNow`, else at most every
  /// kControlsMs (playback): repainting them makes Qt re-upload the window's backing store, which costs far
  /// more than rendering the 3D view.
  /// `alpha` ∈ [0, 1) blends towards the next recorded frame, so playback is smooth at any display rate
  /// although frames are recorded at the control rate (25 Hz by default).
  void showFrame(int frame, bool controlsNow = true, double alpha = 0.0);
  void updateControls();
  double frameTime(int frame) const;

  RobotView3D* view_ = nullptr;
  QToolButton* playButton_ = nullptr;
  QComboBox* speedBox_ = nullptr;
  QSlider* scrub_ = nullptr;
  QLabel* timeLabel_ = nullptr;
  QLabel* statusLabel_ = nullptr;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  QElapsedTimer controlsClock_;  ///< since the slider and time label were last updated
  std::vector<sim::LinkPose>
      blend_;  ///< scratch frame for interpolated poses (reused, no allocation per tick)

  arena::Arena arena_;
  std::vector<Entry> entries_;  ///< [0] = main robot, then comparisons
  double speed_ = 1.0;
  double playTime_ = 0.0;  ///< s of simulated time
  int frame_ = 0;
  int pending_ = 0;           ///< worker jobs not yet returned
  std::uint64_t ticket_ = 0;  ///< bumped by replay(): results of older requests are dropped
};

}  // namespace recolab::widgets
