// SPDX-License-Identifier: GPL-3.0-or-later
// Fitness and signals plots: the data they plot and export equals what they were given.

#include <qcustomplot.h>

#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>

#include "fitness_plot.hpp"
#include "signals_plot.hpp"

using namespace recolab;
using recolab::widgets::FitnessPlot;
using recolab::widgets::SignalsPlot;

namespace {

evolution::GenerationStats stats(int g, double best, double mean, double sd, double worst) {
  evolution::GenerationStats s;
  s.generation = g;
  s.best = best;
  s.mean = mean;
  s.stddev = sd;
  s.worst = worst;
  s.diversity = 0.5 * g;
  s.inbreeding = 1.0 - std::pow(1.0 - 1.0 / 40.0, g);  // Eq. 6.1 with N = 20
  return s;
}

fitness::Score score(double fa, double fd, double ft) {
  fitness::Score s;
  s.fitness = fa + fd + ft;
  s.terms = {{"f_a", fa}, {"f_d", fd}, {"f_t", ft}};
  return s;
}

QStringList readLines(const QString& file) {
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return {};
  QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'));
  if (!lines.isEmpty() && lines.back().isEmpty()) lines.removeLast();
  return lines;
}

/// The graph's points as (key, value) pairs.
QVector<QPointF> points(const QCPGraph* g) {
  QVector<QPointF> out;
  for (auto it = g->data()->constBegin(); it != g->data()->constEnd(); ++it)
    out << QPointF(it->key, it->value);
  return out;
}

}  // namespace

class PlotsTest : public QObject {
  Q_OBJECT
 private slots:
  void fitnessPlotHoldsEveryGeneration();
  void fitnessSetHistoryReplaces();
  void fitnessCsvIsTheInput();
  void fitnessPngIsWritten();
  void signalsPlotHoldsTheRecording();
  void signalsCsvIsTheInput();
};

void PlotsTest::fitnessPlotHoldsEveryGeneration() {
  FitnessPlot plot;
  const std::vector<evolution::GenerationStats> input{
      stats(0, 1.0, 0.5, 0.25, 0.0), stats(1, 2.0, 1.0, 0.5, 0.25), stats(2, 3.5, 2.0, 1.0, 0.5)};
  const std::vector<fitness::Score> best{score(0.1, 0.2, 0.7), score(0.3, 0.2, 1.5), score(0.5, 1.0, 2.0)};
  for (std::size_t i = 0; i < input.size(); ++i) plot.appendGeneration(input[i], best[i]);

  QCOMPARE(plot.generationCount(), 3);
  QCustomPlot* f = plot.fitnessPlot();
  QCOMPARE(f->graphCount(), 5);  // best, mean, worst, band top, band bottom
  const QVector<QPointF> bestLine = points(f->graph(0)), meanLine = points(f->graph(1)),
                         worstLine = points(f->graph(2));
  const QVector<QPointF> top = points(f->graph(3)), bottom = points(f->graph(4));
  QCOMPARE(bestLine.size(), 3);
  for (int i = 0; i < 3; ++i) {
    const auto& s = input[static_cast<std::size_t>(i)];
    QCOMPARE(bestLine[i], QPointF(s.generation, s.best));
    QCOMPARE(meanLine[i], QPointF(s.generation, s.mean));
    QCOMPARE(worstLine[i], QPointF(s.generation, s.worst));
    QCOMPARE(top[i], QPointF(s.generation, s.mean + s.stddev));
    QCOMPARE(bottom[i], QPointF(s.generation, s.mean - s.stddev));
  }
  // The band is a fill between its two bounds.
  QCOMPARE(f->graph(3)->channelFillGraph(), f->graph(4));

  QCustomPlot* t = plot.termsPlot();
  QCOMPARE(t->graphCount(), 3);
  QCOMPARE(t->graph(0)->name(), QStringLiteral("f_a"));
  QCOMPARE(t->graph(2)->name(), QStringLiteral("f_t"));
  QCOMPARE(points(t->graph(1)), (QVector<QPointF>{{0, 0.2}, {1, 0.2}, {2, 1.0}}));
  QCOMPARE(points(t->graph(2)), (QVector<QPointF>{{0, 0.7}, {1, 1.5}, {2, 2.0}}));
}

void PlotsTest::fitnessSetHistoryReplaces() {
  FitnessPlot plot;
  plot.appendGeneration(stats(0, 9, 9, 0, 9), score(1, 1, 1));
  plot.setHistory({stats(0, 1, 0.5, 0.1, 0), stats(1, 2, 1, 0.1, 0.5)});
  QCOMPARE(plot.generationCount(), 2);
  QCOMPARE(points(plot.fitnessPlot()->graph(0)), (QVector<QPointF>{{0, 1}, {1, 2}}));
  QCOMPARE(plot.termsPlot()->graphCount(), 0);
}

void PlotsTest::fitnessCsvIsTheInput() {
  FitnessPlot plot;
  plot.appendGeneration(stats(0, 1.0, 0.5, 0.25, 0.0), score(0.125, 0.25, 0.5));
  fitness::Score onlyTwo;  // a generation whose best robot lacks f_t: empty cell
  onlyTwo.terms = {{"f_d", 0.75}, {"f_a", 1.5}};
  plot.appendGeneration(stats(1, 2.0, 1.0, 0.5, 0.25), onlyTwo);
  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("fitness.csv"));
  QVERIFY(plot.exportCsv(file));
  const double f1 = 1.0 - std::pow(1.0 - 1.0 / 40.0, 1);
  QCOMPARE(
      readLines(file),
      (QStringList{QStringLiteral("generation,best,mean,stddev,worst,diversity,inbreeding,f_a,f_d,f_t"),
                   QStringLiteral("0,1,0.5,0.25,0,0,0,0.125,0.25,0.5"),
                   QStringLiteral("1,2,1,0.5,0.25,0.5,%1,1.5,0.75,").arg(QString::number(f1, 'g', 17))}));
  QVERIFY(!plot.exportCsv(dir.filePath(QStringLiteral("no/such/dir/x.csv"))));
}

void PlotsTest::fitnessPngIsWritten() {
  FitnessPlot plot;
  plot.resize(800, 600);
  for (int g = 0; g < 30; ++g)
    plot.appendGeneration(stats(g, 1.0 + 0.1 * g, 0.5 + 0.08 * g, 0.2, 0.3 + 0.01 * g),
                          score(0.02 * g, 0.5, 0.03 * g));
  QTemporaryDir dir;
  const QString file = qEnvironmentVariableIsSet("RECOLAB_SCREENSHOT_DIR")
                           ? qEnvironmentVariable("RECOLAB_SCREENSHOT_DIR") + QStringLiteral("/gui-plots.png")
                           : dir.filePath(QStringLiteral("fitness.png"));
  QVERIFY(plot.exportPng(file));
  QImage image(file);
  // The two plots stacked as they are laid out in the 800 × 600 widget (the export buttons left out).
  const QSize plots(std::max(plot.fitnessPlot()->width(), plot.termsPlot()->width()),
                    plot.fitnessPlot()->height() + plot.termsPlot()->height());
  QCOMPARE(image.size(), plots);
  QCOMPARE(image.width(), 800);
  QVERIFY(image.height() > 500 && image.height() < 600);
  // The best line's colour is drawn somewhere (not just a blank canvas).
  const QColor best = plot.fitnessPlot()->graph(0)->pen().color();
  int hits = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      hits += std::abs(c.red() - best.red()) + std::abs(c.green() - best.green()) +
                  std::abs(c.blue() - best.blue()) <
              40;
    }
  QVERIFY2(hits > 50, qPrintable(QStringLiteral("best-line pixels: %1").arg(hits)));
}

void PlotsTest::signalsPlotHoldsTheRecording() {
  sim::Recording rec;
  for (int k = 0; k < 4; ++k) {
    sim::Sample s;
    s.t = 0.04 * (k + 1);
    s.inputs = {0.1 * k, -0.2 * k};
    s.outputs = {0.5 + 0.1 * k};
    rec.samples.push_back(s);
  }
  SignalsPlot plot;
  plot.setRecording(rec);
  plot.setRewards({1.5f, 2.5f, -0.5f});
  QCOMPARE(plot.inputPlot()->graphCount(), 2);
  QCOMPARE(plot.outputPlot()->graphCount(), 1);
  QCOMPARE(points(plot.inputPlot()->graph(1)),
           (QVector<QPointF>{{0.04, 0.0}, {0.08, -0.2}, {0.12, -0.4}, {0.16, -0.2 * 3}}));
  QCOMPARE(points(plot.outputPlot()->graph(0)),
           (QVector<QPointF>{{0.04, 0.5}, {0.08, 0.6}, {0.12, 0.7}, {0.16, 0.5 + 0.1 * 3}}));
  QCOMPARE(points(plot.rewardPlot()->graph(0)), (QVector<QPointF>{{0, 1.5}, {1, 2.5}, {2, -0.5}}));

  // Named after the body's I/O layout.
  body::IoLayout layout;
  layout.inputs = {{"Core", 0, body::PartType::Core}, {"P2", 0, body::PartType::IrSensor}};
  layout.outputs = {{"P1", 0, body::PartType::ActiveHinge}};
  plot.setRecording(rec, layout);
  QCOMPARE(plot.inputPlot()->graph(0)->name(), QStringLiteral("Core ax"));
  QCOMPARE(plot.inputPlot()->graph(1)->name(), QStringLiteral("P2 ir"));
  QCOMPARE(plot.outputPlot()->graph(0)->name(), QStringLiteral("P1 motor"));

  plot.clear();
  QCOMPARE(plot.inputPlot()->graphCount(), 0);
  QCOMPARE(plot.rewardPlot()->graph(0)->dataCount(), 0);
}

void PlotsTest::signalsCsvIsTheInput() {
  sim::Recording rec;
  for (int k = 0; k < 2; ++k) {
    sim::Sample s;
    s.t = 0.5 * (k + 1);
    s.inputs = {0.25 * k};
    s.outputs = {1.0 - 0.5 * k};
    rec.samples.push_back(s);
  }
  SignalsPlot plot;
  plot.setRecording(rec);
  plot.setRewards({3.0f, 4.5f});
  QTemporaryDir dir;
  const QString file = dir.filePath(QStringLiteral("signals.csv"));
  QVERIFY(plot.exportCsv(file));
  QCOMPARE(readLines(file), (QStringList{"series,x,value", "reward,0,3", "reward,1,4.5", "input:in0,0.5,0",
                                         "input:in0,1,0.25", "output:out0,0.5,1", "output:out0,1,0.5"}));
  QTemporaryDir pngDir;
  QVERIFY(plot.exportPng(pngDir.filePath(QStringLiteral("signals.png"))));
  QVERIFY(!QImage(pngDir.filePath(QStringLiteral("signals.png"))).isNull());
}

QTEST_MAIN(PlotsTest)
#include "plots_test.moc"
