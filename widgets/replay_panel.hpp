// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Replay of a robot's evaluation in 3D: the RobotView3D plus play/pause, speed, loop and a scrub bar,
/// a trajectory trail, a camera that frames the robot at the start and follows it as it walks, video export
/// (VideoEncoder), and comparison of several robots replayed together in one arena (thesis Fig. 16), each in
/// its own colour and named in a legend. The replay itself (evolution::replayRobot with frames) runs on a
/// worker thread; the result comes back to the GUI thread as an immutable value.

#include <QColor>
#include <QElapsedTimer>
#include <QPointF>
#include <QSize>
#include <QStringList>
#include <QWidget>
#include <cstdint>
#include <functional>
#include <set>
#include <vector>

#include "recolab/evolution/evaluate.hpp"
#include "recolab/evolution/experiment.hpp"

class QAction;
class QComboBox;
class QHBoxLayout;
class QLabel;
class QSlider;
class QTimer;
class QToolButton;

namespace recolab::widgets {

class RobotView3D;
class PrintedPartsSwitch;

/// What recordVideo() writes.
struct VideoOptions {
  QSize size{1280, 720};  ///< px, both even
  int fps = 30;           ///< frames per second of simulated time
  double seconds = -1.0;  ///< simulated seconds from the start; < 0: the whole replay
};

class ReplayPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReplayPanel(QWidget* parent = nullptr);
  ~ReplayPanel() override;

  void setArena(const arena::Arena& arena);
  /// Replays `robot` in `experiment` (its arena, seed handling and trial) on a worker thread; replaces any
  /// robot shown. Emits replayReady() (or replayFailed()) on the GUI thread when done.
  /// The robots compared with it stay (they are replayed in the same arena).
  void replay(const evolution::Experiment& experiment, const robot::Robot& robot, std::uint64_t runSeed);
  /// Adds another robot to replay together with the main one (own colour, named in the legend), computed
  /// on a worker thread too. False (nothing done) if that robot is shown or being computed already.
  bool addComparison(const evolution::Experiment& experiment, const robot::Robot& robot,
                     std::uint64_t runSeed);
  /// Shows an already computed outcome (e.g. from a test or a saved recording), as replay() would.
  void showOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  void addComparisonOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  /// Removes comparison `index` (0 = the first robot added; the main robot is not a comparison).
  void removeComparison(int index);
  /// Removes the comparison robot with this id; false if it is not compared.
  bool removeComparisonRobot(std::uint64_t id);
  void clearComparisons();
  int comparisonCount() const;
  /// Ids of the compared robots, in the order they were added (computing ones not yet included).
  std::vector<std::uint64_t> comparedRobots() const;
  /// The legend's lines: the main robot, then each comparison ("Robot 214", or the name outside a run).
  QStringList legendEntries() const;
  /// The colour of legend line `i` (as drawn in the view).
  QColor legendColour(int i) const;
  /// How a robot is named in the legend and messages.
  static QString robotLabel(const robot::Robot& robot);

  /// Camera follows the main robot (on by default); playback starts again at the end (off by default).
  bool follows() const;
  bool loops() const { return loop_; }
  /// Points the camera at the main robot as posed now (done at the start of every new replay).
  void frameRobot();

  /// Writes the replay as a video (VideoEncoder: .mp4, .webm or .gif through ffmpeg): frames rendered
  /// offscreen at `options.size`, `options.fps` frames per second of simulated time, from the start, with
  /// the camera as it is now (following the robot if on). `progress(done, total)` is called after each
  /// frame; returning false cancels (the partial file is removed). False with `error` set on failure or
  /// cancellation. The frame shown before is shown again afterwards.
  bool recordVideo(const QString& file, const VideoOptions& options, QString* error,
                   const std::function<bool(int done, int total)>& progress = {});
  /// The panel's keyboard commands (also in its Keys menu): each action's shortcut is its key.
  QList<QAction*> keyActions() const;
  /// A text listing the keys and mouse controls (the Keys button's tooltip).
  QString keysHelp() const;

  /// The main robot's recording (empty until replayReady()).
  const sim::Recording& recording() const;
  const robot::Robot& robot() const;
  bool isReady() const { return !entries_.empty() && entries_.front().main; }
  bool isBusy() const { return pending_ > 0; }
  int frameCount() const;
  int currentFrame() const { return frame_; }
  double speed() const { return speed_; }
  bool isPlaying() const;
  RobotView3D* view() const { return view_; }
  /// Colour `i` of the palette (0 = the main robot; comparisons take the first one not in use).
  static QColor robotColour(int i);

 public slots:
  void play();
  void pause();
  void setSpeed(double factor);
  void seek(int frame);
  void setFollow(bool on);
  void setLoop(bool on);
  /// Draws the printed parts and servos instead of the simulated boxes (the "Printed parts" key, P).
  void setPrintedParts(bool on);
  bool printedParts() const;
  /// The message under the controls naming the parts drawn as boxes because a design file cannot be read
  /// (empty when it is hidden).
  QString printedPartsMessage() const;
  /// Asks for a file and records the replay as a video, with a cancellable progress dialog.
  void recordVideoInteractively();

 signals:
  void replayReady();
  void replayFailed(const QString& reason);
  void comparisonReady(int index);
  void frameChanged(int frame);
  /// Looping playback reached the end and started again.
  void looped();
  /// The compared robots changed (added, removed or cleared).
  void comparisonsChanged();

 private:
  struct Entry {
    robot::Robot robot;
    sim::EvaluationOutcome outcome;
    int colour = 0;     ///< robotColour() index
    bool main = false;  ///< the replayed robot (entries_[0] once it has arrived)
  };
  void startWorker(const evolution::Experiment& experiment, const robot::Robot& robot, std::uint64_t runSeed,
                   bool comparison);
  void finished(std::uint64_t ticket, bool comparison, const robot::Robot& robot,
                const sim::EvaluationOutcome& outcome, const QString& error);
  void setMain(const robot::Robot& robot, const sim::EvaluationOutcome& outcome);
  void describe(const Entry& entry);
  bool shownOrPending(const robot::Robot& robot) const;
  int firstComparison() const;
  void rebuildView();
  void rebuildLegend();
  void computeFollowTrack();
  void createActions();
  void tick();
  /// The last frame not after simulated time `t`, and how far `t` is towards the next one (`alpha`).
  int frameAt(double t, double* alpha) const;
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
  QWidget* legend_ = nullptr;
  QHBoxLayout* legendLayout_ = nullptr;
  QToolButton* followButton_ = nullptr;
  QToolButton* loopButton_ = nullptr;
  QToolButton* partsButton_ = nullptr;
  QToolButton* keysButton_ = nullptr;
  QToolButton* recordButton_ = nullptr;
  QAction* playAction_ = nullptr;
  QAction* followAction_ = nullptr;
  QAction* loopAction_ = nullptr;
  PrintedPartsSwitch* printedParts_ = nullptr;  ///< printed parts instead of boxes in the 3D view
  QList<QAction*> keyActions_;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  QElapsedTimer controlsClock_;  ///< since the slider and time label were last updated
  std::vector<sim::LinkPose>
      blend_;  ///< scratch frame for interpolated poses (reused, no allocation per tick)

  arena::Arena arena_;
  std::vector<Entry> entries_;          ///< [0] = main robot (once computed), then comparisons
  std::set<std::uint64_t> pendingIds_;  ///< comparison robots being computed
  std::vector<QPointF> followTrack_;    ///< per frame: the main robot's path smoothed over ±0.5 s (m)
  double speed_ = 1.0;
  bool loop_ = false;
  bool recording_ = false;
  double playTime_ = 0.0;  ///< s of simulated time
  int frame_ = 0;
  int pending_ = 0;                     ///< worker jobs not yet returned
  std::uint64_t ticket_ = 0;            ///< bumped by replay(): results of older requests are dropped
  std::uint64_t comparisonTicket_ = 0;  ///< bumped by clearComparisons(): comparisons computing are dropped
};

}  // namespace recolab::widgets
