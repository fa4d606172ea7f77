// SPDX-License-Identifier: GPL-3.0-or-later
#include "replay_panel.hpp"

#include <QAction>
#include <QComboBox>
#include <QCoreApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QPointer>
#include <QProgressDialog>
#include <QSlider>
#include <QThreadPool>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>

#include "fitness_plot.hpp"
#include "printed_parts_switch.hpp"
#include "robot_view_3d.hpp"
#include "video_encoder.hpp"

namespace recolab::widgets {

namespace {
constexpr int kTickMs = 16;  ///< playback timer: about 60 updates per second (a precise timer)
/// During playback the slider and time label are updated at most this often (ms); the 3D view every tick.
/// Measured under Xvfb/software GL: updating them every frame held playback to 42 fps, at 10 Hz the
/// window presents 150 frames/s (docs/performance-gui.md).
constexpr int kControlsMs = 100;
constexpr std::array<double, 6> kSpeeds{0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
constexpr int kDefaultSpeedIndex = 2;      ///< 1×
constexpr double kFollowHalfWindow = 0.5;  ///< s: the camera follows the robot's path averaged over ±this
constexpr double kKeyZoom = 0.8;           ///< distance factor of the zoom keys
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
  speedBox_->setToolTip(tr("Playback speed (keys [ and ])"));
  scrub_ = new QSlider(Qt::Horizontal, this);
  scrub_->setRange(0, 0);
  timeLabel_ = new QLabel(this);
  statusLabel_ = new QLabel(tr("No robot selected."), this);
  legend_ = new QWidget(this);
  legendLayout_ = new QHBoxLayout(legend_);
  legendLayout_->setContentsMargins(0, 0, 0, 0);
  timer_ = new QTimer(this);
  timer_->setInterval(kTickMs);
  timer_->setTimerType(Qt::PreciseTimer);
  createActions();

  followButton_ = new QToolButton(this);
  followButton_->setDefaultAction(followAction_);
  loopButton_ = new QToolButton(this);
  loopButton_->setDefaultAction(loopAction_);
  partsButton_ = new QToolButton(this);
  partsButton_->setDefaultAction(printedParts_->action());
  keysButton_ = new QToolButton(this);
  keysButton_->setText(tr("Keys"));
  keysButton_->setPopupMode(QToolButton::InstantPopup);
  auto* keysMenu = new QMenu(keysButton_);
  keysMenu->addActions(keyActions_);
  keysMenu->addSeparator();
  for (const QString& hint : {tr("Left drag: orbit"), tr("Middle drag or Shift+left drag: pan"),
                              tr("Wheel: zoom towards the cursor"), tr("Right drag: zoom")})
    keysMenu->addAction(hint)->setEnabled(false);
  keysButton_->setMenu(keysMenu);
  keysButton_->setToolTip(keysHelp());
  recordButton_ = new QToolButton(this);
  recordButton_->setText(tr("Record video…"));
  recordButton_->setToolTip(tr("Write the replay as an MP4, WebM or GIF video (needs ffmpeg)"));
  recordButton_->setEnabled(false);

  auto* controls = new QHBoxLayout;
  controls->addWidget(playButton_);
  controls->addWidget(speedBox_);
  controls->addWidget(scrub_, 1);
  controls->addWidget(timeLabel_);
  controls->addWidget(loopButton_);
  controls->addWidget(followButton_);
  controls->addWidget(partsButton_);
  controls->addWidget(recordButton_);
  controls->addWidget(keysButton_);
  auto* bottom = new QHBoxLayout;
  bottom->addWidget(statusLabel_, 1);
  bottom->addWidget(legend_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_, 1);
  layout->addLayout(controls);
  layout->addWidget(printedParts_->message());
  layout->addLayout(bottom);

  connect(playButton_, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });
  connect(speedBox_, &QComboBox::currentIndexChanged, this,
          [this](int i) { setSpeed(speedBox_->itemData(i).toDouble()); });
  connect(scrub_, &QSlider::valueChanged, this, [this](int f) {
    if (f != frame_) seek(f);
  });
  connect(timer_, &QTimer::timeout, this, &ReplayPanel::tick);
  connect(recordButton_, &QToolButton::clicked, this, &ReplayPanel::recordVideoInteractively);
}

void ReplayPanel::createActions() {
  // Keys work while the panel or the 3D view has the focus; the Keys menu lists them.
  auto add = [this](const QString& text, const QList<QKeySequence>& keys, auto slot) {
    auto* action = new QAction(text, this);
    action->setShortcuts(keys);
    action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(action, &QAction::triggered, this, slot);
    addAction(action);
    keyActions_.push_back(action);
    return action;
  };
  playAction_ = add(tr("Play / pause"), {Qt::Key_Space}, [this] { isPlaying() ? pause() : play(); });
  add(tr("Previous frame"), {Qt::Key_Left}, [this] { seek(frame_ - 1); });
  add(tr("Next frame"), {Qt::Key_Right}, [this] { seek(frame_ + 1); });
  add(tr("Back 1 s"), {Qt::Key_PageUp}, [this] { seek(frameAt(frameTime(frame_) - 1.0, nullptr)); });
  add(tr("Forward 1 s"), {Qt::Key_PageDown}, [this] { seek(frameAt(frameTime(frame_) + 1.0, nullptr)); });
  add(tr("First frame"), {Qt::Key_Home}, [this] { seek(0); });
  add(tr("Last frame"), {Qt::Key_End}, [this] { seek(frameCount() - 1); });
  add(tr("Slower"), {Qt::Key_BracketLeft},
      [this] { speedBox_->setCurrentIndex(std::max(0, speedBox_->currentIndex() - 1)); });
  add(tr("Faster"), {Qt::Key_BracketRight}, [this] {
    speedBox_->setCurrentIndex(std::min(speedBox_->count() - 1, speedBox_->currentIndex() + 1));
  });
  loopAction_ = add(tr("Loop"), {Qt::Key_L}, [this](bool on) { setLoop(on); });
  loopAction_->setCheckable(true);
  loopAction_->setToolTip(tr("Start again at the end (L)"));
  followAction_ = add(tr("Follow robot"), {Qt::Key_F}, [this](bool on) { setFollow(on); });
  followAction_->setCheckable(true);
  followAction_->setChecked(true);
  followAction_->setToolTip(tr("The camera moves with the robot (F)"));
  printedParts_ = new PrintedPartsSwitch(view_, this);
  keyActions_.push_back(printedParts_->action());
  add(tr("Frame the robot"), {Qt::Key_R}, [this] { frameRobot(); });
  add(tr("Whole arena"), {Qt::Key_A}, [this] { view_->homeCamera(); });
  add(tr("Zoom in"), {Qt::Key_Plus, Qt::Key_Equal},
      [this] { view_->zoomAt(QPointF(view_->width() / 2.0, view_->height() / 2.0), kKeyZoom); });
  add(tr("Zoom out"), {Qt::Key_Minus},
      [this] { view_->zoomAt(QPointF(view_->width() / 2.0, view_->height() / 2.0), 1.0 / kKeyZoom); });
}

QList<QAction*> ReplayPanel::keyActions() const {
  return keyActions_;
}

QString ReplayPanel::keysHelp() const {
  QStringList lines;
  for (const QAction* a : keyActions_)
    lines << QStringLiteral("%1: %2").arg(a->shortcut().toString(QKeySequence::NativeText), a->text());
  lines << tr("Left drag: orbit") << tr("Middle drag or Shift+left drag: pan")
        << tr("Wheel: zoom towards the cursor") << tr("Right drag: zoom");
  return lines.join(QLatin1Char('\n'));
}

ReplayPanel::~ReplayPanel() = default;

QString ReplayPanel::robotLabel(const robot::Robot& robot) {
  if (robot.provenance.id != 0) return tr("Robot %1").arg(robot.provenance.id);
  return robot.name.empty() ? tr("Robot") : QString::fromStdString(robot.name);
}

void ReplayPanel::setArena(const arena::Arena& arena) {
  arena_ = arena;
  view_->setArena(arena);
  rebuildView();
  if (isReady()) {
    showFrame(frame_);
    frameRobot();
  }
}

void ReplayPanel::replay(const evolution::Experiment& experiment, const robot::Robot& robot,
                         std::uint64_t runSeed) {
  ++ticket_;  // anything still computing for the main robot belongs to an older request
  pause();
  if (!entries_.empty() && entries_.front().main) entries_.erase(entries_.begin());
  if (!(arena_ == experiment.arena)) {
    arena_ = experiment.arena;
    view_->setArena(arena_);
  }
  rebuildView();
  startWorker(experiment, robot, runSeed, false);
}

bool ReplayPanel::shownOrPending(const robot::Robot& robot) const {
  const std::uint64_t id = robot.provenance.id;
  if (id == 0) return false;  // robots outside a run cannot be told apart: any may be compared
  if (pendingIds_.count(id) != 0) return true;
  return std::any_of(entries_.begin(), entries_.end(),
                     [id](const Entry& e) { return e.robot.provenance.id == id; });
}

bool ReplayPanel::addComparison(const evolution::Experiment& experiment, const robot::Robot& robot,
                                std::uint64_t runSeed) {
  if (shownOrPending(robot)) return false;
  if (robot.provenance.id != 0) pendingIds_.insert(robot.provenance.id);
  startWorker(experiment, robot, runSeed, true);
  return true;
}

void ReplayPanel::startWorker(const evolution::Experiment& experiment, const robot::Robot& robot,
                              std::uint64_t runSeed, bool comparison) {
  ++pending_;
  statusLabel_->setText(tr("Replaying %1…").arg(robotLabel(robot)));
  const std::uint64_t ticket = comparison ? comparisonTicket_ : ticket_;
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
  if (ticket != (comparison ? comparisonTicket_ : ticket_)) return;
  if (comparison) pendingIds_.erase(robot.provenance.id);
  if (!error.isEmpty() || (outcome.recording.frames.empty() && !outcome.valid)) {
    const QString reason = !error.isEmpty() ? error : QString::fromStdString(outcome.invalidReason);
    statusLabel_->setText(tr("Replay of %1 failed: %2").arg(robotLabel(robot), reason));
    if (!comparison) emit replayFailed(reason);
    return;
  }
  if (comparison)
    addComparisonOutcome(robot, outcome);
  else
    showOutcome(robot, outcome);
}

void ReplayPanel::setMain(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  if (!entries_.empty() && entries_.front().main) entries_.erase(entries_.begin());
  // A robot compared before becomes the main one: it is not shown twice.
  if (robot.provenance.id != 0)
    std::erase_if(entries_, [&](const Entry& e) { return e.robot.provenance.id == robot.provenance.id; });
  entries_.insert(entries_.begin(), Entry{robot, outcome, 0, true});
}

void ReplayPanel::showOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  pause();
  setMain(robot, outcome);
  playTime_ = 0.0;
  rebuildView();
  showFrame(0);
  frameRobot();  // the robot fills the view at the start, whatever the arena's size
  describe(entries_.front());
  emit replayReady();
}

void ReplayPanel::addComparisonOutcome(const robot::Robot& robot, const sim::EvaluationOutcome& outcome) {
  if (shownOrPending(robot) && pendingIds_.count(robot.provenance.id) == 0) return;  // shown already
  // The first palette colour no comparison uses (colours stay with their robots when others are removed).
  std::set<int> used;
  for (const auto& e : entries_)
    if (!e.main) used.insert(e.colour);
  int colour = 1;
  while (used.count(colour) != 0) ++colour;  // robotColour() cycles through the palette
  entries_.push_back(Entry{robot, outcome, colour, false});
  rebuildView();
  showFrame(frame_);
  describe(entries_.back());
  emit comparisonReady(static_cast<int>(entries_.size()) - 1);
  emit comparisonsChanged();
}

void ReplayPanel::describe(const Entry& entry) {
  QString text =
      tr("%1: %2 s simulated, %3 frames%4")
          .arg(robotLabel(entry.robot))
          .arg(entry.outcome.seconds, 0, 'f', 2)
          .arg(entry.outcome.recording.frames.size())
          .arg(entry.outcome.valid
                   ? QString()
                   : tr(" (invalid: %1)").arg(QString::fromStdString(entry.outcome.invalidReason)));
  if (comparisonCount() > 0) text = tr("Comparing %1 robots. %2").arg(entries_.size()).arg(text);
  statusLabel_->setText(text);
}

int ReplayPanel::firstComparison() const {
  return !entries_.empty() && entries_.front().main ? 1 : 0;
}

int ReplayPanel::comparisonCount() const {
  return static_cast<int>(entries_.size()) - firstComparison();
}

std::vector<std::uint64_t> ReplayPanel::comparedRobots() const {
  std::vector<std::uint64_t> ids;
  for (std::size_t i = static_cast<std::size_t>(firstComparison()); i < entries_.size(); ++i)
    ids.push_back(entries_[i].robot.provenance.id);
  return ids;
}

void ReplayPanel::removeComparison(int index) {
  if (index < 0 || index >= comparisonCount()) return;
  entries_.erase(entries_.begin() + firstComparison() + index);
  rebuildView();
  showFrame(frame_);
  emit comparisonsChanged();
}

bool ReplayPanel::removeComparisonRobot(std::uint64_t id) {
  const std::vector<std::uint64_t> ids = comparedRobots();
  const auto it = std::find(ids.begin(), ids.end(), id);
  if (it == ids.end()) return false;
  removeComparison(static_cast<int>(it - ids.begin()));
  return true;
}

void ReplayPanel::clearComparisons() {
  ++comparisonTicket_;  // comparisons still computing are dropped when they arrive
  pendingIds_.clear();
  const bool had = comparisonCount() > 0;
  entries_.resize(static_cast<std::size_t>(firstComparison()));
  rebuildView();
  showFrame(frame_);
  if (had) emit comparisonsChanged();
}

QStringList ReplayPanel::legendEntries() const {
  QStringList out;
  for (const auto& e : entries_) out << robotLabel(e.robot);
  return out;
}

QColor ReplayPanel::legendColour(int i) const {
  if (i < 0 || i >= static_cast<int>(entries_.size())) return {};
  return robotColour(entries_[static_cast<std::size_t>(i)].colour);
}

void ReplayPanel::rebuildLegend() {
  while (QLayoutItem* item = legendLayout_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  // The legend is shown while robots are compared: a colour swatch and the robot per entry, and a button
  // that removes a comparison.
  if (comparisonCount() == 0) {
    legend_->hide();
    return;
  }
  for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
    const Entry& e = entries_[static_cast<std::size_t>(i)];
    auto* label = new QLabel(legend_);
    label->setText(QStringLiteral("<span style=\"color:%1\">■</span>&nbsp;%2%3")
                       .arg(robotColour(e.colour).name(), robotLabel(e.robot).toHtmlEscaped(),
                            e.main ? tr(" (selected)") : QString()));
    legendLayout_->addWidget(label);
    label->show();
    if (!e.main) {
      auto* remove = new QToolButton(legend_);
      remove->setText(QStringLiteral("×"));
      remove->setAutoRaise(true);
      remove->setToolTip(tr("Remove %1 from the comparison").arg(robotLabel(e.robot)));
      const std::uint64_t id = e.robot.provenance.id;
      const int index = i - firstComparison();
      connect(remove, &QToolButton::clicked, this, [this, id, index] {
        if (id == 0 || !removeComparisonRobot(id)) removeComparison(index);
      });
      legendLayout_->addWidget(remove);
      remove->show();
    }
  }
  legend_->show();
}
const sim::Recording& ReplayPanel::recording() const {
  static const sim::Recording kEmpty;
  return isReady() ? entries_.front().outcome.recording : kEmpty;
}

const robot::Robot& ReplayPanel::robot() const {
  static const robot::Robot kNone;
  return isReady() ? entries_.front().robot : kNone;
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
  for (const auto& e : entries_) {
    const int index = view_->addRobot(e.robot, robotColour(e.colour));
    std::vector<sim::CorePose> trail;
    trail.reserve(e.outcome.recording.samples.size());
    for (const auto& s : e.outcome.recording.samples) trail.push_back(s.core);
    view_->setTrail(index, trail, 0);
  }
  computeFollowTrack();
  rebuildLegend();
  recordButton_->setEnabled(isReady());
  const QSignalBlocker block(scrub_);
  scrub_->setRange(0, std::max(0, frameCount() - 1));
}

void ReplayPanel::computeFollowTrack() {
  // The camera follows the main robot's path averaged over a window of ±kFollowHalfWindow: a gait's sway
  // and bounce average out, so the camera glides instead of shaking with every step. Near the start and the
  // end the window shrinks symmetrically, so the average never lags behind a robot walking straight.
  followTrack_.clear();
  if (entries_.empty()) return;
  const auto& samples = entries_.front().outcome.recording.samples;
  const int n = static_cast<int>(samples.size());
  if (n == 0) return;
  const double dt = n > 1 ? (samples.back().t - samples.front().t) / (n - 1) : 1.0;
  const int window = dt > 0.0 ? static_cast<int>(std::lround(kFollowHalfWindow / dt)) : 0;
  std::vector<double> sx(static_cast<std::size_t>(n) + 1, 0.0), sy(sx.size(), 0.0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    sx[i + 1] = sx[i] + samples[i].core.x;
    sy[i + 1] = sy[i] + samples[i].core.y;
  }
  followTrack_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int half = std::min({window, i, n - 1 - i});
    const auto lo = static_cast<std::size_t>(i - half), hi = static_cast<std::size_t>(i + half + 1);
    const auto count = static_cast<double>(hi - lo);
    followTrack_.emplace_back((sx[hi] - sx[lo]) / count, (sy[hi] - sy[lo]) / count);
  }
}

double ReplayPanel::frameTime(int frame) const {
  if (entries_.empty()) return 0.0;
  const auto& rec = entries_.front().outcome.recording;
  if (frame >= 0 && static_cast<std::size_t>(frame) < rec.samples.size())
    return rec.samples[static_cast<std::size_t>(frame)].t;
  const int frames = frameCount();
  return frames > 0 ? entries_.front().outcome.seconds * (frame + 1) / frames : 0.0;
}

int ReplayPanel::frameAt(double t, double* alpha) const {
  const int frames = frameCount();
  if (alpha) *alpha = 0.0;
  if (frames == 0 || t <= frameTime(0)) return 0;
  // Frame times increase: the last frame not after t by bisection.
  int lo = 0, hi = frames - 1;
  if (frameTime(hi) <= t) return hi;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (frameTime(mid) <= t ? lo : hi) = mid;
  }
  const double span = frameTime(lo + 1) - frameTime(lo);
  if (alpha && span > 0.0) *alpha = std::clamp((t - frameTime(lo)) / span, 0.0, 1.0);
  return lo;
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
  if (!followTrack_.empty()) {
    const auto f = static_cast<std::size_t>(std::min(frame_, static_cast<int>(followTrack_.size()) - 1));
    QPointF p = followTrack_[f];
    if (alpha > 0.0 && f + 1 < followTrack_.size()) p += alpha * (followTrack_[f + 1] - p);
    view_->setFollowPoint(p.x(), p.y());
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
  if (!isReady() || recording_) return;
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

bool ReplayPanel::follows() const {
  return view_->follows();
}

void ReplayPanel::setFollow(bool on) {
  view_->setFollow(on);
  followAction_->setChecked(on);  // (triggered() is not emitted: no loop back here)
}

void ReplayPanel::setPrintedParts(bool on) {
  printedParts_->setOn(on);
}

bool ReplayPanel::printedParts() const {
  return printedParts_->isOn();
}

QString ReplayPanel::printedPartsMessage() const {
  return printedParts_->message()->isVisibleTo(this) ? printedParts_->message()->text() : QString();
}

void ReplayPanel::setLoop(bool on) {
  loop_ = on;
  loopAction_->setChecked(on);
}

void ReplayPanel::frameRobot() {
  if (isReady()) view_->frameRobot(0);
}

void ReplayPanel::tick() {
  const int frames = frameCount();
  if (loop_ && frames > 0 && frame_ >= frames - 1) {
    // The last frame has been shown: start again.
    clock_.restart();
    seek(0);
    emit looped();
    return;
  }
  // Simulated time advances with wall-clock time × speed; the frame shown is the last one not after it,
  // blended towards the next one, so every tick is a new picture.
  playTime_ += speed_ * static_cast<double>(clock_.restart()) / 1000.0;
  double alpha = 0.0;
  const int f = frameAt(playTime_, &alpha);
  showFrame(f, /*controlsNow=*/false, alpha);
  if (frame_ >= frames - 1 && !loop_) pause();
}

bool ReplayPanel::recordVideo(const QString& file, const VideoOptions& options, QString* error,
                              const std::function<bool(int, int)>& progress) {
  if (!isReady()) {
    *error = tr("no replay to record (select a robot and wait for its replay)");
    return false;
  }
  if (recording_) {
    *error = tr("a video is being recorded already");
    return false;
  }
  if (!view_->context()) {
    *error = tr("the 3D view has not been shown yet");
    return false;
  }
  const double length = entries_.front().outcome.seconds;
  const double seconds = options.seconds > 0.0 ? std::min(options.seconds, length) : length;
  const int total = std::max(1, static_cast<int>(std::lround(seconds * options.fps)));
  VideoEncoder encoder;
  if (!encoder.start(file, options.size, options.fps, error)) return false;
  pause();
  recording_ = true;
  const int shown = frame_;
  const double t0 = frameTime(0);
  bool ok = true;
  for (int k = 0; k < total && ok; ++k) {
    double alpha = 0.0;
    const int f = frameAt(t0 + static_cast<double>(k) / options.fps, &alpha);
    showFrame(f, /*controlsNow=*/true, alpha);
    const QImage image = view_->renderImage(options.size);
    if (image.isNull()) {
      *error = tr("cannot render the 3D view offscreen");
      ok = false;
    } else {
      ok = encoder.write(image, error);
    }
    if (ok && progress && !progress(k + 1, total)) {
      *error = tr("recording cancelled");
      ok = false;
    }
  }
  if (ok)
    ok = encoder.finish(error);
  else
    encoder.cancel();
  recording_ = false;
  seek(shown);
  if (ok)
    statusLabel_->setText(
        tr("Video written: %1 (%2 frames, %3 s)").arg(file).arg(total).arg(seconds, 0, 'f', 2));
  return ok;
}

void ReplayPanel::recordVideoInteractively() {
  if (!isReady()) return;
  const QString mp4 = tr("MP4 video (*.mp4)"), webm = tr("WebM video (*.webm)"),
                gif = tr("GIF animation (*.gif)");
  QString filter = mp4;
  QString file = QFileDialog::getSaveFileName(
      this, tr("Record video"),
      robotLabel(robot()).replace(QLatin1Char(' '), QLatin1Char('-')).toLower() + QStringLiteral(".mp4"),
      QStringList{mp4, webm, gif}.join(QStringLiteral(";;")), &filter);
  if (file.isEmpty()) return;
  if (!VideoEncoder::checkFileName(file).isEmpty())  // the type chosen in the dialog gives the extension
    file += filter == webm  ? QStringLiteral(".webm")
            : filter == gif ? QStringLiteral(".gif")
                            : QStringLiteral(".mp4");
  QProgressDialog dialog(tr("Recording %1…").arg(QFileInfo(file).fileName()), tr("Cancel"), 0, 1, this);
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(0);
  QString error;
  VideoOptions options;
  if (QFileInfo(file).suffix().toLower() == QLatin1String("gif")) {  // for slides and web pages: smaller
    options.size = QSize(640, 360);
    options.fps = 15;
  }
  const bool ok = recordVideo(file, options, &error, [&dialog](int done, int total) {
    dialog.setMaximum(total);
    dialog.setValue(done);
    QCoreApplication::processEvents();
    return !dialog.wasCanceled();
  });
  dialog.reset();
  if (!ok) {
    statusLabel_->setText(tr("Video not written: %1").arg(error));
    if (!dialog.wasCanceled()) QMessageBox::warning(this, tr("Video not written"), error);
  }
}

}  // namespace recolab::widgets
