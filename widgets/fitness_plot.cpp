// SPDX-License-Identifier: GPL-3.0-or-later
#include "fitness_plot.hpp"

#include <qcustomplot.h>

#include <QFile>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QPdfWriter>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTextStream>
#include <QToolButton>
#include <QToolTip>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dialogs.hpp"

namespace recolab::widgets {

namespace plotutil {

void layOut(QWidget& widget) {
  // A never-shown widget gets no resize events: its layout and splitters place their children here.
  if (widget.layout()) widget.layout()->activate();
  for (QSplitter* s : widget.findChildren<QSplitter*>()) s->refresh();
}

bool saveLines(const QString& file, const QStringList& lines) {
  QFile out(file);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) return false;
  QTextStream stream(&out);
  for (const QString& line : lines) stream << line << '\n';
  stream.flush();
  return stream.status() == QTextStream::Ok;
}

void styleInteractive(QCustomPlot& plot) {
  plot.setInteractions(QCP::iRangeDrag | QCP::iRangeZoom | QCP::iSelectPlottables | QCP::iSelectLegend);
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont(plot.font().family(), 8));
  // The legend stands right of the axes, in its own layout column, so it never hides data.
  plot.plotLayout()->addElement(0, 1, plot.legend);
  plot.plotLayout()->setColumnStretchFactor(1, 0.001);
  plot.legend->setMargins(QMargins(4, 2, 4, 2));
  plot.setNoAntialiasingOnDrag(true);
}

QColor paletteColor(int i) {
  // Okabe-Ito: distinguishable with the common colour-vision deficiencies.
  static constexpr std::array<QRgb, 8> kPalette{0xff0072b2, 0xffd55e00, 0xff009e73, 0xffcc79a7,
                                                0xffe69f00, 0xff56b4e9, 0xfff0e442, 0xff000000};
  return QColor::fromRgb(kPalette[static_cast<std::size_t>(i) % kPalette.size()]);
}

std::pair<QCPGraph*, QCPGraph*> addBand(QCustomPlot& plot, const QColor& fill, const QString& name) {
  // A channel fill between two invisible lines.
  QCPGraph* high = plot.addGraph();
  QCPGraph* low = plot.addGraph();
  high->setPen(Qt::NoPen);
  low->setPen(Qt::NoPen);
  high->setBrush(fill);
  high->setChannelFillGraph(low);
  low->removeFromLegend();
  if (name.isEmpty())
    high->removeFromLegend();
  else
    high->setName(name);
  return {high, low};
}

void rescaleWithMargin(QCustomPlot& plot) {
  constexpr double kRangeMargin = 1.08;  // y range shown / data range
  plot.rescaleAxes();
  plot.yAxis->scaleRange(kRangeMargin, plot.yAxis->range().center());
}

QString csvNumber(double v) {
  return QString::number(v, 'g', 17);
}
/// A small row of export buttons for a plot widget.
QHBoxLayout* makeExportButtons(QWidget* owner, const std::function<void(const QString&)>& png,
                               const std::function<void(const QString&)>& csv,
                               const std::function<void(const QString&)>& pdf,
                               const std::function<void(const QString&)>& svg, QLabel* readout) {
  auto* row = new QHBoxLayout;
  if (readout)
    row->addWidget(readout, 1);
  else
    row->addStretch(1);
  const auto addButton = [&](const QString& kind, const QString& extension,
                             const std::function<void(const QString&)>& save) {
    if (!save) return;
    auto* button = new QToolButton(owner);
    button->setText(QObject::tr("Export %1…").arg(kind));
    QObject::connect(button, &QToolButton::clicked, owner, [owner, kind, extension, save] {
      const QString file = askSaveFileName(owner, QObject::tr("Export %1").arg(kind), {},
                                           QStringLiteral("%1 (*%2)").arg(kind, extension), extension);
      if (!file.isEmpty()) save(file);
    });
    row->addWidget(button);
  };
  addButton(QStringLiteral("PNG"), QStringLiteral(".png"), png);
  addButton(QStringLiteral("PDF"), QStringLiteral(".pdf"), pdf);
  addButton(QStringLiteral("SVG"), QStringLiteral(".svg"), svg);
  addButton(QStringLiteral("CSV"), QStringLiteral(".csv"), csv);
  return row;
}

namespace {

/// The sizes `plots` are drawn at: their on-screen sizes, or a fallback for a plot never laid out.
std::vector<QSize> exportSizes(const std::vector<QCustomPlot*>& plots) {
  constexpr QSize kFallback{800, 300};  // px, a plot never laid out (hidden widget)
  std::vector<QSize> sizes;
  sizes.reserve(plots.size());
  for (QCustomPlot* p : plots) sizes.push_back(p->width() > 10 && p->height() > 10 ? p->size() : kFallback);
  return sizes;
}

/// The size of `sizes` stacked top to bottom: the widest width, the summed heights.
QSize stackedSize(const std::vector<QSize>& sizes) {
  QSize total(0, 0);
  for (const QSize& s : sizes) total = QSize(std::max(total.width(), s.width()), total.height() + s.height());
  return total;
}

/// Draws `plots` (at `sizes`, see exportSizes) stacked top to bottom as vectors onto `device`, one pixel of
/// a plot one unit of the device. False if painting cannot begin or end (e.g. the file cannot be written).
bool paintPlotsStacked(QPaintDevice& device, const std::vector<QCustomPlot*>& plots,
                       const std::vector<QSize>& sizes) {
  QCPPainter painter;
  if (!painter.begin(&device)) return false;
  int y = 0;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    painter.save();
    painter.translate(0, y);
    plots[i]->toPainter(&painter, sizes[i].width(), sizes[i].height());
    painter.restore();
    y += sizes[i].height();
  }
  return painter.end();
}

}  // namespace

bool savePlotsPdf(const std::vector<QCustomPlot*>& plots, const QString& file) {
  const std::vector<QSize> sizes = exportSizes(plots);
  const QSize size = stackedSize(sizes);
  if (size.isEmpty()) return false;
  QPdfWriter writer(file);
  if (!writer.setPageSize(QPageSize(QSizeF(size), QPageSize::Point))) return false;
  writer.setPageMargins(QMarginsF(0, 0, 0, 0));
  writer.setResolution(72);  // one pixel of the plot is one point of the page
  writer.setCreator(QStringLiteral("ReCoLab"));
  return paintPlotsStacked(writer, plots, sizes);
}

bool savePlotsPng(const std::vector<QCustomPlot*>& plots, const QString& file) {
  const std::vector<QSize> sizes = exportSizes(plots);
  const QSize size = stackedSize(sizes);
  if (size.isEmpty()) return false;
  // The plots drawn anew into an image (not a grab of the widget): the same drawing at any window state,
  // hidden or off screen included.
  QImage image(size, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::white);
  return paintPlotsStacked(image, plots, sizes) && image.save(file, "PNG");
}

bool savePlotsSvg(const std::vector<QCustomPlot*>& plots, const QString& file) {
  const std::vector<QSize> sizes = exportSizes(plots);
  const QSize size = stackedSize(sizes);
  if (size.isEmpty()) return false;
  QSvgGenerator generator;
  generator.setFileName(file);
  generator.setSize(size);
  generator.setViewBox(QRect(QPoint(0, 0), size));
  generator.setResolution(96);  // one pixel of the plot is one CSS pixel of the drawing's width and height
  generator.setTitle(QStringLiteral("ReCoLab plot"));
  generator.setDescription(QStringLiteral("Created by ReCoLab"));
  return paintPlotsStacked(generator, plots, sizes);
}

QString nearestPointText(const QCustomPlot& plot, const QPointF& pixel, const QString& xName, int xDecimals) {
  constexpr double kReachPixels = 30;  // farther from every point: no readout
  double bestDistance = std::numeric_limits<double>::infinity();
  QString text;
  for (int g = 0; g < plot.graphCount(); ++g) {
    const QCPGraph* graph = plot.graph(g);
    if (graph->pen().style() == Qt::NoPen || !graph->visible() || graph->dataCount() == 0) continue;
    // The points nearest in x (data sorted by key), then the nearest of those on screen.
    const double key = graph->keyAxis()->pixelToCoord(pixel.x());
    auto it = graph->data()->findBegin(key, true);
    for (int k = 0; k < 3 && it != graph->data()->constEnd(); ++k, ++it) {
      if (std::isnan(it->value)) continue;
      const double dx = graph->keyAxis()->coordToPixel(it->key) - pixel.x();
      const double dy = graph->valueAxis()->coordToPixel(it->value) - pixel.y();
      const double d = std::hypot(dx, dy);
      if (d < bestDistance && d <= kReachPixels) {
        bestDistance = d;
        text = QStringLiteral("%1 %2 — %3: %4")
                   .arg(xName, QString::number(it->key, 'f', xDecimals), graph->name(),
                        QString::number(it->value, 'g', 6));
      }
    }
  }
  return text;
}

void attachHoverReadout(QCustomPlot* plot, QLabel* readout, const QString& xName, int xDecimals) {
  QObject::connect(plot, &QCustomPlot::mouseMove, readout, [plot, readout, xName, xDecimals](QMouseEvent* e) {
    const QString text = nearestPointText(*plot, e->position(), xName, xDecimals);
    if (text.isEmpty()) {
      QToolTip::hideText();
      return;
    }
    readout->setText(text);
    QToolTip::showText(e->globalPosition().toPoint(), text, plot);
  });
}

QLabel* makeReadout(QWidget* owner) {
  auto* label = new QLabel(owner);
  label->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // long text never moves the buttons
  label->setToolTip(QObject::tr("The point nearest the mouse; drag to pan, the wheel zooms"));
  return label;
}

}  // namespace plotutil

namespace {
// Graph indices in the fitness plot.
constexpr int kBest = 0, kMean = 1, kWorst = 2, kBandHigh = 3, kBandLow = 4;
constexpr int kBandAlpha = 60;  ///< opacity of the ±1 std band (0..255)
}  // namespace

FitnessPlot::FitnessPlot(QWidget* parent) : QWidget(parent) {
  fitness_ = new QCustomPlot(this);
  terms_ = new QCustomPlot(this);
  plotutil::styleInteractive(*fitness_);
  plotutil::styleInteractive(*terms_);
  fitness_->xAxis->setLabel(tr("generation"));
  fitness_->yAxis->setLabel(tr("fitness"));
  terms_->xAxis->setLabel(tr("generation"));
  terms_->yAxis->setLabel(tr("best's terms"));

  const std::array<std::pair<QString, QColor>, 3> lines{{{tr("best"), plotutil::paletteColor(0)},
                                                         {tr("mean"), plotutil::paletteColor(2)},
                                                         {tr("worst"), plotutil::paletteColor(1)}}};
  for (const auto& [name, colour] : lines) {
    QCPGraph* g = fitness_->addGraph();
    g->setName(name);
    g->setPen(QPen(colour, 2));
  }
  // The band: mean ± std (graphs kBandHigh, kBandLow).
  QColor bandColour = plotutil::paletteColor(2);
  bandColour.setAlpha(kBandAlpha);
  plotutil::addBand(*fitness_, bandColour, tr("mean ± std"));

  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(fitness_);
  splitter->addWidget(terms_);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  readout_ = plotutil::makeReadout(this);
  plotutil::attachHoverReadout(fitness_, readout_, tr("generation"), 0);
  plotutil::attachHoverReadout(terms_, readout_, tr("generation"), 0);
  layout->addLayout(plotutil::makeExportButtons(
      this, [this](const QString& f) { exportPng(f); }, [this](const QString& f) { exportCsv(f); },
      [this](const QString& f) { exportPdf(f); }, [this](const QString& f) { exportSvg(f); }, readout_));
  layout->addWidget(splitter, 1);
}

QString FitnessPlot::readoutText() const {
  return readout_->text();
}

void FitnessPlot::clear() {
  history_.clear();
  termValues_.clear();
  termNames_.clear();
  for (int i = 0; i < fitness_->graphCount(); ++i) fitness_->graph(i)->data()->clear();
  terms_->clearGraphs();
  queueReplot();
}

void FitnessPlot::setHistory(const std::vector<evolution::GenerationStats>& history) {
  clear();
  for (const auto& s : history) appendData(s, nullptr);
  queueReplot();
}

void FitnessPlot::setHistory(const std::vector<evolution::GenerationStats>& history,
                             const std::vector<fitness::Score>& bestScores) {
  clear();
  for (std::size_t i = 0; i < history.size(); ++i)
    appendData(history[i], i < bestScores.size() ? &bestScores[i] : nullptr);
  queueReplot();
}

void FitnessPlot::appendGeneration(const evolution::GenerationStats& stats, const fitness::Score& bestScore) {
  appendData(stats, &bestScore);
  queueReplot();
}

int FitnessPlot::termGraph(const std::string& name) {
  const auto it = std::find(termNames_.begin(), termNames_.end(), name);
  if (it != termNames_.end()) return static_cast<int>(it - termNames_.begin());
  termNames_.push_back(name);
  QCPGraph* g = terms_->addGraph();
  g->setName(QString::fromStdString(name));
  g->setPen(QPen(plotutil::paletteColor(static_cast<int>(termNames_.size()) - 1), 2));
  g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 4));
  return static_cast<int>(termNames_.size()) - 1;
}

void FitnessPlot::appendData(const evolution::GenerationStats& s, const fitness::Score* bestScore) {
  history_.push_back(s);
  termValues_.push_back(bestScore ? bestScore->terms : std::vector<std::pair<std::string, double>>{});
  const double x = s.generation;
  fitness_->graph(kBest)->addData(x, s.best);
  fitness_->graph(kMean)->addData(x, s.mean);
  fitness_->graph(kWorst)->addData(x, s.worst);
  fitness_->graph(kBandHigh)->addData(x, s.mean + s.stddev);
  fitness_->graph(kBandLow)->addData(x, s.mean - s.stddev);
  if (bestScore)
    for (const auto& [name, value] : bestScore->terms) terms_->graph(termGraph(name))->addData(x, value);
}

void FitnessPlot::queueReplot() {
  // Rescaling is linear in the points shown; drawing is deferred to the event loop and coalesced.
  for (QCustomPlot* p : {fitness_, terms_}) plotutil::rescaleWithMargin(*p);
  fitness_->replot(QCustomPlot::rpQueuedReplot);
  terms_->replot(QCustomPlot::rpQueuedReplot);
}

bool FitnessPlot::exportPng(const QString& file) {
  plotutil::layOut(*this);
  return plotutil::savePlotsPng({fitness_, terms_}, file);
}

bool FitnessPlot::exportPdf(const QString& file) {
  plotutil::layOut(*this);
  return plotutil::savePlotsPdf({fitness_, terms_}, file);
}

bool FitnessPlot::exportSvg(const QString& file) {
  plotutil::layOut(*this);
  return plotutil::savePlotsSvg({fitness_, terms_}, file);
}

bool FitnessPlot::exportCsv(const QString& file) {
  QStringList header{QStringLiteral("generation"), QStringLiteral("best"),  QStringLiteral("mean"),
                     QStringLiteral("stddev"),     QStringLiteral("worst"), QStringLiteral("diversity"),
                     QStringLiteral("inbreeding")};
  for (const auto& name : termNames_) header << QString::fromStdString(name);
  QStringList lines{header.join(',')};
  for (std::size_t row = 0; row < history_.size(); ++row) {
    const auto& s = history_[row];
    QStringList cells{QString::number(s.generation),    plotutil::csvNumber(s.best),
                      plotutil::csvNumber(s.mean),      plotutil::csvNumber(s.stddev),
                      plotutil::csvNumber(s.worst),     plotutil::csvNumber(s.diversity),
                      plotutil::csvNumber(s.inbreeding)};
    for (const auto& name : termNames_) {
      const auto& terms = termValues_[row];
      const auto it =
          std::find_if(terms.begin(), terms.end(), [&](const auto& t) { return t.first == name; });
      cells << (it == terms.end() ? QString() : plotutil::csvNumber(it->second));
    }
    lines << cells.join(',');
  }
  return plotutil::saveLines(file, lines);
}

}  // namespace recolab::widgets
