// SPDX-License-Identifier: GPL-3.0-or-later
// The replay panel's playback: the 3D view rebuilt from the robots replayed, the camera's follow track,
// frames in simulated time (blended between recorded frames), the controls, play / pause / speed / seek /
// follow / loop, the playback timer's tick, and recording the replay as a video.
#include <QCoreApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSlider>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cmath>

#include "printed_parts_switch.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"
#include "video_encoder.hpp"

namespace recolab::widgets {

namespace {
/// During playback the slider and time label are updated at most this often (ms); the 3D view every tick.
/// Measured under Xvfb/software GL: updating them every frame held playback to 42 fps, at 10 Hz the
/// window presents 150 frames/s (docs/performance-gui.md).
constexpr int kControlsMs = 100;
constexpr double kFollowHalfWindow = 0.5;  ///< s: the camera follows the robot's path averaged over ±this
}  // namespace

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
