// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Live fitness plot: best/mean/worst fitness per generation with a ±1 std band, and the fitness
/// terms of each generation's best robot (e.g. A*'s f_a, f_d, f_t) below. Zoom (wheel) and pan (drag) with
/// the mouse; hovering shows the nearest point's generation and value; export as PNG, PDF or SVG (both
/// vector), or CSV.

#include <QColor>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "recolab/evolution/run_store.hpp"
#include "recolab/fitness/fitness.hpp"

class QCPGraph;
class QCustomPlot;
class QHBoxLayout;
class QLabel;

namespace recolab::widgets {

/// Small helpers shared by the plot widgets (PNG, PDF and SVG of plots, CSV lines, plot styling).
namespace plotutil {

/// Lays `widget` out as it would be shown (its layout, its splitters' children), so that a widget never shown
/// exports its plots at their sizes.
void layOut(QWidget& widget);
/// Writes `lines` joined by '\n' (with a trailing newline) to `file`. False on I/O failure.
bool saveLines(const QString& file, const QStringList& lines);
/// Mouse zoom/pan on both axes, legend on, plottables selectable.
void styleInteractive(QCustomPlot& plot);
/// The i-th colour of a qualitative palette (distinct lines).
QColor paletteColor(int i);
/// A band: two pen-less graphs added to `plot`, the space between them filled with `fill`. Only the upper
/// edge is in the legend, named `name` (neither is when `name` is empty). Returns (upper, lower).
std::pair<QCPGraph*, QCPGraph*> addBand(QCustomPlot& plot, const QColor& fill, const QString& name);
/// Fits both axes to the data, with a little headroom so lines on the range's edge stay visible.
void rescaleWithMargin(QCustomPlot& plot);
/// A number as CSV text: shortest round-trip form.
QString csvNumber(double v);
/// A row with `readout` (if given) on the left and "Export PNG…" / "Export PDF…" / "Export SVG…" / "Export
/// CSV…" buttons on the right that ask for a file (the extension added if missing) and call `png` / `pdf` /
/// `svg` / `csv` (no button for an empty one).
QHBoxLayout* makeExportButtons(QWidget* owner, const std::function<void(const QString&)>& png,
                               const std::function<void(const QString&)>& csv,
                               const std::function<void(const QString&)>& pdf = {},
                               const std::function<void(const QString&)>& svg = {},
                               QLabel* readout = nullptr);
/// `plots` stacked top to bottom at their on-screen sizes, drawn as vectors into one PDF page. False if the
/// file cannot be written.
bool savePlotsPdf(const std::vector<QCustomPlot*>& plots, const QString& file);
/// The same drawing as savePlotsPdf, rendered into a PNG image one pixel per pixel of the plots. False if
/// the file cannot be written.
bool savePlotsPng(const std::vector<QCustomPlot*>& plots, const QString& file);
/// The same drawing as savePlotsPdf, as a vector SVG (QSvgGenerator) sized in pixels of the plots. False if
/// the file cannot be written.
bool savePlotsSvg(const std::vector<QCustomPlot*>& plots, const QString& file);
/// The data point of a drawn line nearest to `pixel` (within a few pixels' reach of the lines), as "<x
/// name> X — <graph>: value"; "" when no point is near.
QString nearestPointText(const QCustomPlot& plot, const QPointF& pixel, const QString& xName, int xDecimals);
/// Hovering `plot` shows nearestPointText in `readout` and as a tooltip.
void attachHoverReadout(QCustomPlot* plot, QLabel* readout, const QString& xName, int xDecimals);
/// A label for attachHoverReadout: elided, never widening its row.
QLabel* makeReadout(QWidget* owner);

}  // namespace plotutil

class FitnessPlot : public QWidget {
  Q_OBJECT
 public:
  explicit FitnessPlot(QWidget* parent = nullptr);

  /// Replaces everything shown by `history` (no term plot: terms come with appendGeneration or the
  /// overload below).
  void setHistory(const std::vector<evolution::GenerationStats>& history);
  /// Replaces everything shown; `bestScores[i]` is the score of the best robot of `history[i]`.
  void setHistory(const std::vector<evolution::GenerationStats>& history,
                  const std::vector<fitness::Score>& bestScores);
  /// Adds one generation. Cheap: the data is appended and the replot is queued for the event loop, so a
  /// run posting generations quickly never stalls on drawing.
  void appendGeneration(const evolution::GenerationStats& stats, const fitness::Score& bestScore);
  void clear();

  /// The visible plots as one PNG image (both panels). False if the file cannot be written.
  bool exportPng(const QString& file);
  /// Both plots as one vector PDF page. False if the file cannot be written.
  bool exportPdf(const QString& file);
  /// Both plots as one vector SVG drawing (the PDF's layout). False if the file cannot be written.
  bool exportSvg(const QString& file);
  /// One row per generation: generation,best,mean,stddev,worst,diversity,inbreeding, then one column per
  /// term name (in order of first appearance; empty where a generation lacks that term).
  bool exportCsv(const QString& file);

  /// For tests and the main window.
  QCustomPlot* fitnessPlot() const { return fitness_; }
  QCustomPlot* termsPlot() const { return terms_; }
  int generationCount() const { return static_cast<int>(history_.size()); }
  const std::vector<std::string>& termNames() const { return termNames_; }
  /// What the hover readout shows (the point nearest the mouse), "" before any hover.
  QString readoutText() const;

 private:
  void appendData(const evolution::GenerationStats& stats, const fitness::Score* bestScore);
  int termGraph(const std::string& name);
  void queueReplot();

  QCustomPlot* fitness_ = nullptr;
  QCustomPlot* terms_ = nullptr;
  QLabel* readout_ = nullptr;
  std::vector<evolution::GenerationStats> history_;
  /// termValues_[generation row] = (name, value) pairs of that generation's best robot.
  std::vector<std::vector<std::pair<std::string, double>>> termValues_;
  std::vector<std::string> termNames_;  ///< graph i of terms_ plots termNames_[i]
};

}  // namespace recolab::widgets
