// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Video files from rendered frames through the `ffmpeg` program (Debian package `ffmpeg`): raw RGB
/// frames are piped to its standard input, so no image files are written on the way. The container and
/// codec follow the file's extension: .mp4 (H.264), .webm (VP9) or .gif (a palette per frame).

#include <QImage>
#include <QSize>
#include <QString>
#include <memory>

class QProcess;

namespace recolab::widgets {

class VideoEncoder {
 public:
  VideoEncoder();
  ~VideoEncoder();  ///< cancels an encoding that was not finished
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// The ffmpeg program found in PATH, empty if there is none.
  static QString findFfmpeg();
  /// The error for a file name whose extension is not .mp4, .webm or .gif; empty if it is one of them.
  static QString checkFileName(const QString& file);

  /// Starts ffmpeg writing `file` from frames of `size` (width and height even, for H.264 and VP9) at
  /// `fps` frames per second. False with `error` set if the file type, the size or ffmpeg is wrong.
  bool start(const QString& file, const QSize& size, int fps, QString* error);
  /// Sends one frame (converted to RGB, scaled if its size differs). False if ffmpeg has stopped.
  bool write(const QImage& frame, QString* error);
  /// Closes the input and waits for ffmpeg to write the file; false with ffmpeg's message if it failed.
  bool finish(QString* error);
  /// Stops ffmpeg and removes the partial file.
  void cancel();
  int framesWritten() const { return frames_; }

 private:
  QString ffmpegError() const;

  std::unique_ptr<QProcess> process_;
  QString file_;
  QSize size_;
  int frames_ = 0;
};

}  // namespace recolab::widgets
