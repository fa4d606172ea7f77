// SPDX-License-Identifier: GPL-3.0-or-later
// The replay panel: its controls and keys, replaying the main robot and the compared ones on worker threads,
// and the legend. Playback, the camera's follow track and video recording are in replay_panel_playback.cpp.
#include "replay_panel.hpp"

#include <QAction>
#include <QComboBox>
#include <QCoreApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QPointer>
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

namespace recolab::widgets {

namespace {
constexpr int kTickMs = 16;  ///< playback timer: about 60 updates per second (a precise timer)
constexpr std::array<double, 6> kSpeeds{0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
constexpr int kDefaultSpeedIndex = 2;  ///< 1×
constexpr double kKeyZoom = 0.8;       ///< distance factor of the zoom keys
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

}  // namespace recolab::widgets
