// SPDX-License-Identifier: GPL-3.0-or-later
#include "replay_panel.hpp"

#include <QComboBox>
#include <QCoreApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QPointer>
#include <QSlider>
#include <QThreadPool>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <exception>

#include "fitness_plot.hpp"
#include "robot_view_3d.hpp"

namespace recolab::widgets {

namespace {
constexpr int kTickMs = 16;  ///< playback timer: about 60 updates per second (a precise timer)
/// During playback the slider and time label are updated at most this often (ms); the 3D view every tick.
/// Measured under Xvfb/software GL: updating them every frame held playback to 42 fps, at 10 Hz the
/// window presents 150 frames/s (docs/performance-gui.md).
constexpr int kControlsMs = 100;
constexpr std::array<double, 6> kSpeeds{0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
constexpr int kDefaultSpeedIndex = 2;  ///< 1×
}  // namespace

QColor ReplayPanel::robotColour(int i) {
  // The main robot in orange; comparisons in colours far from it and from the scene's (goal green,
  // obstacle purple, floor grey).
  static constexpr std::array<QRgb, 4> kComparison{0xff0072b2, 0xffcc79a7, 0xff56b4e9, 0xfff0e442};
  return i == 0 ? QColor(255, 140, 20)
                : QColor::fromRgb(kComparison[static_cast<std::size_t>(i - 1) % kComparison.size()]);
}

ReplayPanel::ReplayPanel(QWidget* parent) : QWidget(parent) {
  view_ = new RobotView3D(this);
  playButton_ = new QToolButton(this);
  playButton_->setText(tr("Play"));
  playButton_->setCheckable(true);
  speedBox_ = new QComboBox(this);
  for (double s : kSpeeds) speedBox_->addItem(QStringLiteral("%1×").arg(s), s);
  speedBox_->setCurrentIndex(kDefaultSpeedIndex);
  scrub_ = new QSlider(Qt::Horizontal, this);
  scrub_->setRange(0, 0);
  timeLabel_ = new QLabel(this);
  statusLabel_ = new QLabel(tr("No robot selected."), this);
  timer_ = new QTimer(this);
  timer_->setInterval(kTickMs);
  timer_->setTimerType(Qt::PreciseTimer);

  auto* controls = new QHBoxLayout;
  controls->addWidget(playButton_);
  controls->addWidget(speedBox_);
  controls->addWidget(scrub_, 1);
  controls->addWidget(timeLabel_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_, 1);
  layout->addLayout(controls);
  layout->addWidget(statusLabel_);

  connect(playButton_, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });
  connect(speedBox_, &QComboBox::currentIndexChanged, this,
          [this](int i) { setSpeed(speedBox_->itemData(i).toDouble()); });
  connect(scrub_, &QSlider::valueChanged, this, [this](int f) {
    if (f != frame_) seek(f);
  });
  connect(timer_, &QTimer::timeout, this, &ReplayPanel::tick);
}

ReplayPanel::~ReplayPanel() = default;

void ReplayPanel::setArena(const arena::Arena& arena) {
  arena_ = arena;
  view_->setArena(arena);
  rebuildView();
}

void ReplayPanel::replay(const evolution::Experiment& experiment, const robot::Robot& robot,
                         std::uint64_t runSeed) {
  ++ticket_;  // anything still computing belongs to an older request
  pause();
  entries_.clear();
  if (!(arena_ == experiment.arena)) {
    arena_ = experiment.arena;
    view_->setArena(arena_);
  }
  rebuildView();
  startWorker(experiment, robot, runSeed, false);
}

void ReplayPanel::addComparison(const evolution::Experiment& experiment, const robot::Robot& robot,
                                std::uint64_t runSeed) {
  startWorker(experiment, robot, runSeed, true);
}

void ReplayPanel::startWorker(const evolution::Experiment& experiment, const robot::Robot& robot,
                              std::uint64_t runSeed, bool comparison) {
  ++pending_;
  statusLabel_->setText(tr("Replaying %1…").arg(QString::fromStdString(robot.name)));
  const std::uint64_t ticket = ticket_;
  QPointer<ReplayPanel> self(this);
  // The worker owns copies of its inputs; the result is handed to the GUI thread by a queued call on the
  // application object, and dropped there if this panel is gone.
  QThreadPool::globalInstance()->start([self, ticket, comparison, experiment, robot, runSeed] {
    sim::EvaluationOutcome outcome;
    QString error;
    try {
      outcome = evolution::replayRobot(experiment, robot, runSeed, true);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(
        QCoreApplication::instance(),
        [self, ticket, comparison, robot, outcome = std::move(outcome), error] {
          if (self) self->finished(ticket, comparison, robot, outcome, error);
        },
        Qt::QueuedConnection);
  });
}

void ReplayPanel::finished(std::uint64_t ticket, bool comparison, const robot::Robot& robot,
                           const sim::EvaluationOutcome& outcome, const QString& error) {
  --pending_;
  if (ticket != ticket_) return;
  if (!error.isEmpty() || (!comparison && outcome.recording.frames.empty() && !outcome.valid)) {
    const QString reason = !error.isEmpty() ? error : QString::fromStdString(outcome.invalidReason);
    statusLabel_->setText(tr("Replay failed: %1").arg(reason));
    emit replayFailed(reason);
    return;
  }
  if (comparison) {
    if (entries_.empty()) return;  // nothing to compare against any more
    addComparisonOutcome(robot, outcome);
  } else {
    showOutcome(robot, outcome);
  }
}

void ReplayPanel::showOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  pause();
  entries_.clear();
  addEntry(robot, outcome);
  playTime_ = 0.0;
  rebuildView();
  showFrame(0);
  emit replayReady();
}

void ReplayPanel::addComparisonOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  addEntry(robot, outcome);
  rebuildView();
  showFrame(frame_);
  emit comparisonReady(static_cast<int>(entries_.size()) - 1);
}

void ReplayPanel::addEntry(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  entries_.push_back({robot, outcome});
  QString text =
      tr("%1: %2 s simulated, %3 frames%4")
          .arg(QString::fromStdString(robot.name))
          .arg(outcome.seconds, 0, 'f', 2)
          .arg(outcome.recording.frames.size())
          .arg(outcome.valid ? QString()
                             : tr(" (invalid: %1)").arg(QString::fromStdString(outcome.invalidReason)));
  if (entries_.size() > 1) text = tr("Comparing %1 robots. Last added: %2").arg(entries_.size()).arg(text);
  statusLabel_->setText(text);
}

void ReplayPanel::clearComparisons() {
  if (entries_.size() > 1) entries_.resize(1);
  rebuildView();
  showFrame(frame_);
}

const sim::Recording& ReplayPanel::recording() const {
  static const sim::Recording kEmpty;
  return entries_.empty() ? kEmpty : entries_.front().outcome.recording;
}

const robot::Robot& ReplayPanel::robot() const {
  static const robot::Robot kNone;
  return entries_.empty() ? kNone : entries_.front().robot;
}

int ReplayPanel::frameCount() const {
  int n = 0;
  for (const auto& e : entries_) n = std::max(n, static_cast<int>(e.outcome.recording.frames.size()));
  return n;
}

bool ReplayPanel::isPlaying() const {
  return timer_->isActive();
}

void ReplayPanel::rebuildView() {
  view_->clearRobots();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& e = entries_[i];
    const int index = view_->addRobot(e.robot, robotColour(static_cast<int>(i)));
    std::vector<sim::CorePose> trail;
    trail.reserve(e.outcome.recording.samples.size());
    for (const auto& s : e.outcome.recording.samples) trail.push_back(s.core);
    view_->setTrail(index, trail, 0);
  }
  const QSignalBlocker block(scrub_);
  scrub_->setRange(0, std::max(0, frameCount() - 1));
}

double ReplayPanel::frameTime(int frame) const {
  if (entries_.empty()) return 0.0;
  const auto& rec = entries_.front().outcome.recording;
  if (frame >= 0 && static_cast<std::size_t>(frame) < rec.samples.size())
    return rec.samples[static_cast<std::size_t>(frame)].t;
  const int frames = frameCount();
  return frames > 0 ? entries_.front().outcome.seconds * (frame + 1) / frames : 0.0;
}

void ReplayPanel::showFrame(int frame, bool controlsNow, double alpha) {
  const int frames = frameCount();
  frame_ = frames > 0 ? std::clamp(frame, 0, frames - 1) : 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& rec = entries_[i].outcome.recording;
    const int index = static_cast<int>(i);
    if (!rec.frames.empty()) {
      const auto own = static_cast<std::size_t>(std::min(frame_, static_cast<int>(rec.frames.size()) - 1));
      const auto& at = rec.frames[own];
      if (alpha > 0.0 && own + 1 < rec.frames.size() && rec.frames[own + 1].size() == at.size()) {
        const auto& next = rec.frames[own + 1];
        blend_.resize(at.size());
        for (std::size_t l = 0; l < at.size(); ++l) blend_[l] = sim::interpolate(at[l], next[l], alpha);
        view_->setLinkPoses(index, blend_);
      } else {
        view_->setLinkPoses(index, at);
      }
    }
    view_->setTrailCount(index, std::min(frame_ + 1, static_cast<int>(rec.samples.size())));
  }
  if (controlsNow || frame_ >= frames - 1 || !controlsClock_.isValid() ||
      controlsClock_.elapsed() >= kControlsMs)
    updateControls();
  emit frameChanged(frame_);
}

void ReplayPanel::updateControls() {
  {
    const QSignalBlocker block(scrub_);
    scrub_->setValue(frame_);
  }
  timeLabel_->setText(tr("%1 s").arg(frameTime(frame_), 0, 'f', 2));
  controlsClock_.start();
}

void ReplayPanel::play() {
  if (entries_.empty()) return;
  if (frame_ >= frameCount() - 1) seek(0);  // replay from the start once at the end
  playTime_ = frameTime(frame_);
  clock_.start();
  timer_->start();
  const QSignalBlocker block(playButton_);
  playButton_->setChecked(true);
  playButton_->setText(tr("Pause"));
}

void ReplayPanel::pause() {
  timer_->stop();
  updateControls();  // the slider and label show exactly where playback stopped
  const QSignalBlocker block(playButton_);
  playButton_->setChecked(false);
  playButton_->setText(tr("Play"));
}

void ReplayPanel::setSpeed(double factor) {
  if (factor > 0.0) speed_ = factor;
  const int i = speedBox_->findData(factor);
  if (i >= 0 && i != speedBox_->currentIndex()) speedBox_->setCurrentIndex(i);
}

void ReplayPanel::seek(int frame) {
  showFrame(frame);
  playTime_ = frameTime(frame_);
}

void ReplayPanel::tick() {
  // Simulated time advances with wall-clock time × speed; the frame shown is the last one not after it,
  // blended towards the next one.
  playTime_ += speed_ * static_cast<double>(clock_.restart()) / 1000.0;
  const int frames = frameCount();
  int f = frame_;
  while (f + 1 < frames && frameTime(f + 1) <= playTime_) ++f;
  // Between two recorded frames the view shows the blend of both, so every tick is a new picture.
  double alpha = 0.0;
  if (f + 1 < frames) {
    const double span = frameTime(f + 1) - frameTime(f);
    if (span > 0.0) alpha = std::clamp((playTime_ - frameTime(f)) / span, 0.0, 1.0);
  }
  showFrame(f, /*controlsNow=*/false, alpha);
  if (frame_ >= frames - 1) pause();
}

}  // namespace recolab::widgets
