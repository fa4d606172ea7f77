// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared pieces of the Qt Test programs (tests/widgets): settings kept apart from the user's, and a probe
// of the GUI thread's responsiveness.

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <algorithm>

namespace recolab::test {

/// Points QSettings at a test-only organisation and application, so a test never reads or changes the
/// user's recent files and window state. Call it in initTestCase().
inline void useTestSettings(const QString& program) {
  QCoreApplication::setOrganizationName(QStringLiteral("ReCoLab-test"));
  QCoreApplication::setApplicationName(program);
}

/// Measures the longest gap between consecutive runs of a fast timer on the GUI thread.
class LatencyProbe {
 public:
  static constexpr int kIntervalMs = 5;  ///< how often the probe timer wants to run

  LatencyProbe() {
    timer_.setInterval(kIntervalMs);
    QObject::connect(&timer_, &QTimer::timeout, [this] { worst_ = std::max(worst_, clock_.restart()); });
    clock_.start();
    timer_.start();
  }
  qint64 worstGapMs() const { return worst_; }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 worst_ = 0;
};

}  // namespace recolab::test
