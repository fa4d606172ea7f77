// SPDX-License-Identifier: GPL-3.0-or-later
#include "video_encoder.hpp"

#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QStandardPaths>
#include <QStringList>

namespace recolab::widgets {

namespace {
constexpr int kStartMs = 10'000;    ///< for ffmpeg to start
constexpr int kWriteMs = 60'000;    ///< for ffmpeg to take one frame
constexpr int kFinishMs = 300'000;  ///< for ffmpeg to encode what is left and write the file
constexpr int kMaxSide = 8192;      ///< px

QStringList codecArguments(const QString& suffix) {
  if (suffix == QLatin1String("mp4"))
    return {QStringLiteral("-c:v"),      QStringLiteral("libx264"), QStringLiteral("-preset"),
            QStringLiteral("veryfast"),  QStringLiteral("-crf"),    QStringLiteral("20"),
            QStringLiteral("-pix_fmt"),  QStringLiteral("yuv420p"), QStringLiteral("-movflags"),
            QStringLiteral("+faststart")};
  if (suffix == QLatin1String("webm"))
    return {QStringLiteral("-c:v"),      QStringLiteral("libvpx-vp9"), QStringLiteral("-b:v"),
            QStringLiteral("0"),         QStringLiteral("-crf"),       QStringLiteral("34"),
            QStringLiteral("-deadline"), QStringLiteral("realtime"),   QStringLiteral("-cpu-used"),
            QStringLiteral("8"),         QStringLiteral("-pix_fmt"),   QStringLiteral("yuv420p")};
  // GIF: a palette per frame, computed from that frame (one palette for the whole clip would make ffmpeg
  // hold every frame in memory until the input ends).
  return {QStringLiteral("-filter_complex"),
          QStringLiteral("split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1"),
          QStringLiteral("-loop"), QStringLiteral("0")};
}
}  // namespace

VideoEncoder::VideoEncoder() = default;

VideoEncoder::~VideoEncoder() {
  if (process_) cancel();
}

QString VideoEncoder::findFfmpeg() {
  return QStandardPaths::findExecutable(QStringLiteral("ffmpeg"));
}

QString VideoEncoder::checkFileName(const QString& file) {
  const QString suffix = QFileInfo(file).suffix().toLower();
  if (suffix == QLatin1String("mp4") || suffix == QLatin1String("webm") || suffix == QLatin1String("gif"))
    return {};
  return QStringLiteral("%1: unknown video type '%2' (the file name must end in .mp4, .webm or .gif)")
      .arg(file, suffix.isEmpty() ? QStringLiteral("no extension") : suffix);
}

bool VideoEncoder::start(const QString& file, const QSize& size, int fps, QString* error) {
  if (QString e = checkFileName(file); !e.isEmpty()) {
    *error = e;
    return false;
  }
  if (size.width() < 2 || size.height() < 2 || size.width() > kMaxSide || size.height() > kMaxSide ||
      size.width() % 2 != 0 || size.height() % 2 != 0) {
    *error = QStringLiteral("video size %1x%2: width and height must be even numbers from 2 to %3")
                 .arg(size.width())
                 .arg(size.height())
                 .arg(kMaxSide);
    return false;
  }
  if (fps < 1 || fps > 240) {
    *error = QStringLiteral("video frame rate %1: must be 1 to 240 frames per second").arg(fps);
    return false;
  }
  const QString ffmpeg = findFfmpeg();
  if (ffmpeg.isEmpty()) {
    *error = QStringLiteral(
        "video export needs the program 'ffmpeg', which is not installed (not found in PATH); on Debian "
        "or Ubuntu install the package 'ffmpeg'");
    return false;
  }
  file_ = file;
  size_ = size;
  frames_ = 0;
  process_ = std::make_unique<QProcess>();
  process_->setProcessChannelMode(QProcess::SeparateChannels);
  process_->setStandardOutputFile(QProcess::nullDevice());
  QStringList args{QStringLiteral("-hide_banner"),
                   QStringLiteral("-loglevel"),
                   QStringLiteral("error"),
                   QStringLiteral("-y"),
                   QStringLiteral("-f"),
                   QStringLiteral("rawvideo"),
                   QStringLiteral("-pixel_format"),
                   QStringLiteral("rgb24"),
                   QStringLiteral("-video_size"),
                   QStringLiteral("%1x%2").arg(size.width()).arg(size.height()),
                   QStringLiteral("-framerate"),
                   QString::number(fps),
                   QStringLiteral("-i"),
                   QStringLiteral("pipe:0")};
  args += codecArguments(QFileInfo(file).suffix().toLower());
  args += {QStringLiteral("-r"), QString::number(fps), file};
  process_->start(ffmpeg, args);
  if (!process_->waitForStarted(kStartMs)) {
    *error = QStringLiteral("cannot start %1: %2").arg(ffmpeg, process_->errorString());
    process_.reset();
    return false;
  }
  return true;
}

QString VideoEncoder::ffmpegError() const {
  const QString text = QString::fromLocal8Bit(process_->readAllStandardError()).trimmed();
  return text.isEmpty() ? QStringLiteral("ffmpeg stopped (exit status %1)").arg(process_->exitCode())
                        : QStringLiteral("ffmpeg: %1").arg(text);
}

bool VideoEncoder::write(const QImage& frame, QString* error) {
  if (!process_ || process_->state() != QProcess::Running) {
    *error = process_ ? ffmpegError() : QStringLiteral("the video encoder is not running");
    return false;
  }
  QImage rgb = frame.convertToFormat(QImage::Format_RGB888);
  if (rgb.size() != size_) rgb = rgb.scaled(size_, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
  const auto rowBytes = static_cast<qint64>(size_.width()) * 3;
  QByteArray bytes;
  bytes.reserve(static_cast<qsizetype>(rowBytes * size_.height()));
  for (int y = 0; y < size_.height(); ++y)  // QImage rows are padded to 4 bytes; ffmpeg's are not
    bytes.append(reinterpret_cast<const char*>(rgb.constScanLine(y)), static_cast<qsizetype>(rowBytes));
  if (process_->write(bytes) != bytes.size()) {
    *error = ffmpegError();
    return false;
  }
  // One frame in flight at most: ffmpeg reads as fast as it encodes, memory stays bounded.
  while (process_->bytesToWrite() > 0) {
    if (!process_->waitForBytesWritten(kWriteMs)) {
      *error = ffmpegError();
      return false;
    }
  }
  ++frames_;
  return true;
}

bool VideoEncoder::finish(QString* error) {
  if (!process_) {
    *error = QStringLiteral("the video encoder is not running");
    return false;
  }
  process_->closeWriteChannel();
  const bool ended = process_->waitForFinished(kFinishMs);
  const bool ok = ended && process_->exitStatus() == QProcess::NormalExit && process_->exitCode() == 0;
  if (!ok) {
    *error = ended ? ffmpegError() : QStringLiteral("ffmpeg did not finish writing %1").arg(file_);
    cancel();
    return false;
  }
  process_.reset();
  return true;
}

void VideoEncoder::cancel() {
  if (!process_) return;
  process_->kill();
  process_->waitForFinished(kStartMs);
  process_.reset();
  QFile::remove(file_);
}

}  // namespace recolab::widgets
