// SPDX-License-Identifier: GPL-3.0-or-later
// Plots: hovering the fitness or signals plot reads out the nearest point (its generation or time and its
// value), the mouse zooms and pans them, and they export as a PNG of the plots themselves (drawn anew, not a
// grab of the widget), a vector PDF of nonzero size and a vector
// SVG (well-formed XML, sized, drawn with paths rather than an embedded bitmap), beside the CSV export.

#include <qcustomplot.h>

#include <QFile>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <QtTest>

#include "fitness_plot.hpp"
#include "signals_plot.hpp"

using recolab::widgets::FitnessPlot;
using recolab::widgets::SignalsPlot;

namespace {

recolab::evolution::GenerationStats stats(int generation, double best, double mean, double worst) {
  recolab::evolution::GenerationStats s;
  s.generation = generation;
  s.best = best;
  s.mean = mean;
  s.worst = worst;
  s.stddev = 0.1;
  return s;
}

QByteArray head(const QString& file, int bytes) {
  QFile f(file);
  return f.open(QIODevice::ReadOnly) ? f.read(bytes) : QByteArray();
}

/// What an SVG file holds, read with QXmlStreamReader.
struct SvgSummary {
  bool wellFormed = false;
  QString root;  ///< the root element's name
  QString width, height;
  int vectorElements = 0;  ///< <path>, <polyline>, <polygon>, <line>, <rect>
  int images = 0;          ///< <image>: an embedded bitmap
};

SvgSummary readSvg(const QString& file) {
  SvgSummary summary;
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) return summary;
  QXmlStreamReader xml(&f);
  while (!xml.atEnd()) {
    if (xml.readNext() != QXmlStreamReader::StartElement) continue;
    const QString name = xml.name().toString();
    if (summary.root.isEmpty()) {
      summary.root = name;
      summary.width = xml.attributes().value(QStringLiteral("width")).toString();
      summary.height = xml.attributes().value(QStringLiteral("height")).toString();
    }
    if (name == QLatin1String("path") || name == QLatin1String("polyline") ||
        name == QLatin1String("polygon") || name == QLatin1String("line") || name == QLatin1String("rect"))
      ++summary.vectorElements;
    if (name == QLatin1String("image")) ++summary.images;
  }
  summary.wellFormed = !xml.hasError();
  return summary;
}

void verifyVectorSvg(const QString& file) {
  QVERIFY(QFileInfo::exists(file));
  const SvgSummary svg = readSvg(file);
  QVERIFY(svg.wellFormed);
  QCOMPARE(svg.root, QStringLiteral("svg"));
  QVERIFY(!svg.width.isEmpty());
  QVERIFY(!svg.height.isEmpty());
  QVERIFY(svg.vectorElements > 0);
  QCOMPARE(svg.images, 0);
}

/// Moves the mouse over `plot` to the pixel of data point (key, value).
void hover(QCustomPlot* plot, double key, double value) {
  const QPointF at(plot->xAxis->coordToPixel(key), plot->yAxis->coordToPixel(value));
  QMouseEvent move(QEvent::MouseMove, at, plot->mapToGlobal(at), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(plot, &move);
}

class PlotReadoutExportTest : public QObject {
  Q_OBJECT

 private slots:
  void hoverReadoutShowsTheNearestPoint() {
    FitnessPlot plot;
    plot.resize(800, 600);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    for (int g = 0; g < 5; ++g) plot.appendGeneration(stats(g, 5.0 + g, 2.0, 0.0), {});
    plot.fitnessPlot()->replot();
    QVERIFY(plot.readoutText().isEmpty());
    hover(plot.fitnessPlot(), 2, 7.0);
    QCOMPARE(plot.readoutText(), QStringLiteral("generation 2 — best: 7"));
    hover(plot.fitnessPlot(), 3, 2.0);
    QCOMPARE(plot.readoutText(), QStringLiteral("generation 3 — mean: 2"));
    if (qEnvironmentVariableIsSet("RECOLAB_SCREENSHOT_DIR"))  // for a look at the readout
      plot.grab().save(qEnvironmentVariable("RECOLAB_SCREENSHOT_DIR") + QStringLiteral("/plot-readout.png"));

    // The mouse zooms and pans both axes.
    const QCP::Interactions i = plot.fitnessPlot()->interactions();
    QVERIFY(i.testFlag(QCP::iRangeDrag) && i.testFlag(QCP::iRangeZoom));

    SignalsPlot signalsPlot;
    signalsPlot.resize(800, 600);
    signalsPlot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&signalsPlot));
    signalsPlot.setRewards({1.0f, 3.5f, 2.0f});
    signalsPlot.rewardPlot()->replot();
    hover(signalsPlot.rewardPlot(), 1, 3.5);
    QCOMPARE(signalsPlot.readoutText(), QStringLiteral("episode 1 — reward per episode: 3.5"));
  }

  void pngExportRendersThePlotsNotAGrabOfTheWidget() {
    // Shown: the image is the two plots stacked at their sizes, without the export buttons and readout
    // around them, and the best line is drawn in it.
    QTemporaryDir dir;
    FitnessPlot plot;
    plot.resize(800, 600);
    plot.show();
    QVERIFY(QTest::qWaitForWindowExposed(&plot));
    for (int g = 0; g < 10; ++g) plot.appendGeneration(stats(g, 1.0 + g, 0.5 + g / 2.0, 0.1), {});
    const QString png = dir.filePath(QStringLiteral("shown.png"));
    QVERIFY(plot.exportPng(png));
    const QImage shown(png);
    const QSize plots(std::max(plot.fitnessPlot()->width(), plot.termsPlot()->width()),
                      plot.fitnessPlot()->height() + plot.termsPlot()->height());
    QCOMPARE(shown.size(), plots);
    QVERIFY(shown.size() != plot.size());
    const QColor best = QColor::fromRgb(0xff0072b2);  // the best line's colour (the palette's first)
    auto drawn = [&](const QImage& image) {
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
          const QColor c = image.pixelColor(x, y);
          if (std::abs(c.red() - best.red()) + std::abs(c.green() - best.green()) +
                  std::abs(c.blue() - best.blue()) <
              30)
            return true;
        }
      return false;
    };
    QVERIFY(drawn(shown));

    // Never shown (e.g. exported from a hidden tab): drawn all the same, at the plots' export size.
    FitnessPlot hidden;
    for (int g = 0; g < 10; ++g) hidden.appendGeneration(stats(g, 1.0 + g, 0.5 + g / 2.0, 0.1), {});
    const QString hiddenPng = dir.filePath(QStringLiteral("hidden.png"));
    QVERIFY(hidden.exportPng(hiddenPng));
    const QImage image(hiddenPng);
    QVERIFY(!image.isNull());
    QVERIFY(drawn(image));
    QVERIFY(!hidden.exportPng(dir.filePath(QStringLiteral("no/such/dir/x.png"))));
  }

  void exportWritesPngPdfAndSvg() {
    QTemporaryDir dir;
    FitnessPlot plot;
    plot.resize(800, 600);
    for (int g = 0; g < 10; ++g) plot.appendGeneration(stats(g, 1.0 + g, 0.5 + g / 2.0, 0.1), {});
    const QString png = dir.filePath(QStringLiteral("fitness.png"));
    const QString pdf = dir.filePath(QStringLiteral("fitness.pdf"));
    QVERIFY(plot.exportPng(png));
    QVERIFY(plot.exportPdf(pdf));
    QCOMPARE(head(png, 8), QByteArray("\x89PNG\r\n\x1a\n"));
    QCOMPARE(head(pdf, 4), QByteArray("%PDF"));
    QVERIFY(QFileInfo(png).size() > 1000);
    QVERIFY(QFileInfo(pdf).size() > 1000);

    SignalsPlot signalsPlot;
    signalsPlot.setRewards({1.0f, 2.0f});
    const QString spdf = dir.filePath(QStringLiteral("signals.pdf"));
    QVERIFY(signalsPlot.exportPdf(spdf));
    QCOMPARE(head(spdf, 4), QByteArray("%PDF"));
    QVERIFY(QFileInfo(spdf).size() > 1000);
    QVERIFY(!plot.exportPdf(dir.filePath(QStringLiteral("no/such/dir/x.pdf"))));

    const QString svg = dir.filePath(QStringLiteral("fitness.svg"));
    QVERIFY(plot.exportSvg(svg));
    verifyVectorSvg(svg);
    if (QTest::currentTestFailed()) return;
    const QString ssvg = dir.filePath(QStringLiteral("signals.svg"));
    QVERIFY(signalsPlot.exportSvg(ssvg));
    verifyVectorSvg(ssvg);
    if (QTest::currentTestFailed()) return;
    QVERIFY(!plot.exportSvg(dir.filePath(QStringLiteral("no/such/dir/x.svg"))));
  }
};

}  // namespace

QTEST_MAIN(PlotReadoutExportTest)
#include "plot_readout_export_test.moc"
