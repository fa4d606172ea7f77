// SPDX-License-Identifier: GPL-3.0-or-later
#include "signals_plot.hpp"

#include <qcustomplot.h>

#include <QLabel>
#include <QSplitter>
#include <QVBoxLayout>
#include <array>

#include "fitness_plot.hpp"

namespace recolab::widgets {

namespace {

QStringList numberedNames(const QString& prefix, std::size_t count) {
  QStringList names;
  for (std::size_t i = 0; i < count; ++i) names << prefix + QString::number(i);
  return names;
}

QString imuName(int ioId) {
  static constexpr std::array<const char*, body::kImuInputs> kNames{"ax", "ay", "az", "wx", "wy", "wz"};
  return ioId >= 0 && ioId < body::kImuInputs ? QString::fromLatin1(kNames[static_cast<std::size_t>(ioId)])
                                              : QString::number(ioId);
}

QString channelName(const body::IoChannel& c, bool input) {
  const QString part = QString::fromStdString(c.partId);
  if (input && body::isCore(c.partType)) return part + QLatin1Char(' ') + imuName(c.ioId);
  if (input)
    return part + (c.partType == body::PartType::IrSensor ? QStringLiteral(" ir") : QStringLiteral(" light"));
  return part + QStringLiteral(" motor");
}

void resetPlot(QCustomPlot& plot, const QStringList& names) {
  plot.clearGraphs();
  for (int i = 0; i < names.size(); ++i) {
    QCPGraph* g = plot.addGraph();
    g->setName(names[i]);
    g->setPen(QPen(plotutil::paletteColor(i), 1.5));
  }
}

}  // namespace

SignalsPlot::SignalsPlot(QWidget* parent) : QWidget(parent) {
  rewards_ = new QCustomPlot(this);
  inputs_ = new QCustomPlot(this);
  outputs_ = new QCustomPlot(this);
  for (QCustomPlot* p : {rewards_, inputs_, outputs_}) plotutil::styleInteractive(*p);
  rewards_->xAxis->setLabel(tr("learning episode"));
  rewards_->yAxis->setLabel(tr("reward"));
  inputs_->xAxis->setLabel(tr("time (s)"));
  inputs_->yAxis->setLabel(tr("sensor inputs"));
  outputs_->xAxis->setLabel(tr("time (s)"));
  outputs_->yAxis->setLabel(tr("motor outputs"));
  outputs_->yAxis->setRange(0.0, 1.0);

  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(rewards_);
  splitter->addWidget(outputs_);
  splitter->addWidget(inputs_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  readout_ = plotutil::makeReadout(this);
  plotutil::attachHoverReadout(rewards_, readout_, tr("episode"), 0);
  plotutil::attachHoverReadout(inputs_, readout_, tr("t (s)"), 3);
  plotutil::attachHoverReadout(outputs_, readout_, tr("t (s)"), 3);
  layout->addLayout(plotutil::makeExportButtons(
      this, [this](const QString& f) { exportPng(f); }, [this](const QString& f) { exportCsv(f); },
      [this](const QString& f) { exportPdf(f); }, [this](const QString& f) { exportSvg(f); }, readout_));
  layout->addWidget(splitter, 1);
  setRewards({});
}

QString SignalsPlot::readoutText() const {
  return readout_->text();
}

bool SignalsPlot::exportPdf(const QString& file) {
  plotutil::layOut(*this);
  for (QCustomPlot* p : {rewards_, inputs_, outputs_}) p->replot();
  return plotutil::savePlotsPdf({rewards_, outputs_, inputs_}, file);
}

bool SignalsPlot::exportSvg(const QString& file) {
  plotutil::layOut(*this);
  for (QCustomPlot* p : {rewards_, inputs_, outputs_}) p->replot();
  return plotutil::savePlotsSvg({rewards_, outputs_, inputs_}, file);
}

void SignalsPlot::clear() {
  recording_ = {};
  inputNames_.clear();
  outputNames_.clear();
  inputs_->clearGraphs();
  outputs_->clearGraphs();
  inputs_->replot(QCustomPlot::rpQueuedReplot);
  outputs_->replot(QCustomPlot::rpQueuedReplot);
  setRewards({});
}

void SignalsPlot::setRecording(const sim::Recording& recording) {
  const std::size_t ins = recording.samples.empty() ? 0 : recording.samples.front().inputs.size();
  const std::size_t outs = recording.samples.empty() ? 0 : recording.samples.front().outputs.size();
  fill(recording, numberedNames(QStringLiteral("in"), ins), numberedNames(QStringLiteral("out"), outs));
}

void SignalsPlot::setRecording(const sim::Recording& recording, const body::IoLayout& layout) {
  QStringList ins, outs;
  for (const auto& c : layout.inputs) ins << channelName(c, true);
  for (const auto& c : layout.outputs) outs << channelName(c, false);
  fill(recording, ins, outs);
}

void SignalsPlot::fill(const sim::Recording& recording, const QStringList& inputNames,
                       const QStringList& outputNames) {
  recording_.samples = recording.samples;  // frames are for the 3D view, not needed here
  recording_.frames.clear();
  inputNames_ = inputNames;
  outputNames_ = outputNames;
  resetPlot(*inputs_, inputNames_);
  resetPlot(*outputs_, outputNames_);
  // Build each channel's vectors once and hand them over in one call (setData sorts already-sorted data
  // in linear time), rather than thousands of addData calls.
  const int samples = static_cast<int>(recording_.samples.size());
  QVector<double> t(samples);
  for (int k = 0; k < samples; ++k) t[k] = recording_.samples[static_cast<std::size_t>(k)].t;
  auto channel = [&](bool input, int i) {
    QVector<double> v(samples);
    for (int k = 0; k < samples; ++k) {
      const auto& s = recording_.samples[static_cast<std::size_t>(k)];
      const auto& values = input ? s.inputs : s.outputs;
      v[k] = static_cast<std::size_t>(i) < values.size() ? values[static_cast<std::size_t>(i)] : qQNaN();
    }
    return v;
  };
  for (int i = 0; i < inputNames_.size(); ++i) inputs_->graph(i)->setData(t, channel(true, i), true);
  for (int i = 0; i < outputNames_.size(); ++i) outputs_->graph(i)->setData(t, channel(false, i), true);
  inputs_->rescaleAxes();
  outputs_->xAxis->rescale();
  inputs_->replot(QCustomPlot::rpQueuedReplot);
  outputs_->replot(QCustomPlot::rpQueuedReplot);
}

void SignalsPlot::setRewards(const std::vector<float>& rewards) {
  rewardValues_ = rewards;
  rewards_->clearGraphs();
  QCPGraph* g = rewards_->addGraph();
  g->setName(rewards.empty() ? tr("reward per episode (learning off)") : tr("reward per episode"));
  g->setPen(QPen(plotutil::paletteColor(0), 1.5));
  QVector<double> x(static_cast<int>(rewards.size())), y(static_cast<int>(rewards.size()));
  for (int i = 0; i < x.size(); ++i) {
    x[i] = i;
    y[i] = rewards[static_cast<std::size_t>(i)];
  }
  g->setData(x, y, true);
  rewards_->rescaleAxes();
  rewards_->replot(QCustomPlot::rpQueuedReplot);
}

bool SignalsPlot::exportPng(const QString& file) {
  plotutil::layOut(*this);
  return plotutil::savePlotsPng({rewards_, outputs_, inputs_}, file);
}

bool SignalsPlot::exportCsv(const QString& file) {
  QStringList lines{QStringLiteral("series,x,value")};
  for (std::size_t i = 0; i < rewardValues_.size(); ++i)
    lines << QStringLiteral("reward,%1,%2").arg(i).arg(plotutil::csvNumber(rewardValues_[i]));
  auto series = [&](bool input) {
    const QStringList& names = input ? inputNames_ : outputNames_;
    for (int c = 0; c < names.size(); ++c)
      for (const auto& s : recording_.samples) {
        const auto& values = input ? s.inputs : s.outputs;
        if (static_cast<std::size_t>(c) >= values.size()) continue;
        lines << QStringLiteral("%1:%2,%3,%4")
                     .arg(input ? QStringLiteral("input") : QStringLiteral("output"), names[c],
                          plotutil::csvNumber(s.t), plotutil::csvNumber(values[static_cast<std::size_t>(c)]));
      }
  };
  series(true);
  series(false);
  return plotutil::saveLines(file, lines);
}

}  // namespace recolab::widgets
