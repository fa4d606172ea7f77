// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Signals of one robot: reward per learning episode (ReCoAl), and the motor outputs and sensor
/// inputs over time of its replayed evaluation. Zoom (wheel) and pan (drag) with the mouse; hovering shows
/// the nearest point's time (or episode) and value; export as PNG, PDF or SVG (both vector), or CSV.

#include <QString>
#include <QStringList>
#include <QWidget>
#include <vector>

#include "recolab/body/body.hpp"
#include "recolab/sim/simulation.hpp"

class QCustomPlot;
class QLabel;

namespace recolab::widgets {

class SignalsPlot : public QWidget {
  Q_OBJECT
 public:
  explicit SignalsPlot(QWidget* parent = nullptr);

  /// Shows the inputs and outputs of every recorded sample against time (channels named in0.., out0..).
  void setRecording(const sim::Recording& recording);
  /// Same, naming the channels after the body's I/O layout ("Core ax", "P3 ir", "P5 motor").
  void setRecording(const sim::Recording& recording, const body::IoLayout& layout);
  /// Total reward of each learning episode (empty: learning off; the panel says so).
  void setRewards(const std::vector<float>& rewards);
  void clear();

  bool exportPng(const QString& file);
  /// The three plots as one vector PDF page.
  bool exportPdf(const QString& file);
  /// The three plots as one vector SVG drawing (the PDF's layout).
  bool exportSvg(const QString& file);
  /// What the hover readout shows, "" before any hover.
  QString readoutText() const;
  /// Long ("tidy") format, one row per point: series,x,value — series is "reward" (x = episode),
  /// "input:<channel>" or "output:<channel>" (x = time, s).
  bool exportCsv(const QString& file);

  /// For tests.
  QCustomPlot* rewardPlot() const { return rewards_; }
  QCustomPlot* inputPlot() const { return inputs_; }
  QCustomPlot* outputPlot() const { return outputs_; }

 private:
  void fill(const sim::Recording& recording, const QStringList& inputNames, const QStringList& outputNames);

  QCustomPlot* rewards_ = nullptr;
  QCustomPlot* inputs_ = nullptr;
  QCustomPlot* outputs_ = nullptr;
  QLabel* readout_ = nullptr;
  sim::Recording recording_;
  std::vector<float> rewardValues_;
  QStringList inputNames_, outputNames_;
};

}  // namespace recolab::widgets
