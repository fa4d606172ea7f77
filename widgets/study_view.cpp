// SPDX-License-Identifier: GPL-3.0-or-later
// The study compare view: opening a study directory or a list of run databases, re-reading their runs on a
// worker (study_scan.cpp reads the files), the cells' summaries and curves, and the table and plot.
#include "study_view.hpp"

#include <qcustomplot.h>

#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMetaObject>
#include <QSplitter>
#include <QTableWidget>
#include <QThreadPool>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

#include "file_paths.hpp"
#include "fitness_plot.hpp"
#include "recolab/evolution/study.hpp"
#include "study_scan.hpp"

namespace recolab::widgets {

namespace fs = std::filesystem;

namespace {

constexpr int kRefreshMs = 2000;    ///< re-read interval while the view is visible
constexpr int kCellBandAlpha = 50;  ///< opacity of a cell's ±1 sd band (0..255)
constexpr int kMaxErrorsShown = 8;
constexpr int kPlotHeight = 450, kTableHeight = 200;  ///< initial split (pixels, scaled to the view)

using studyscan::CellLayout;
using studyscan::RunCache;
using studyscan::RunFiles;

std::pair<double, double> meanAndSampleSd(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double sum = 0;
  for (const double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return {mean, 0.0};
  double squares = 0;
  for (const double x : v) squares += (x - mean) * (x - mean);
  return {mean, std::sqrt(squares / static_cast<double>(v.size() - 1))};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

QString fixed2(double v) {
  return QString::number(v, 'f', 2);
}

QString runsText(int n) {
  return n == 1 ? QObject::tr("1 run") : QObject::tr("%1 runs").arg(n);
}

/// "s3 at generation 4 of 10", "s3 starting".
QString progressText(const StudyRunData& r, bool withLabel) {
  const QString who = withLabel ? QString::fromStdString(r.label) + QLatin1Char(' ') : QString();
  if (r.generation < 0) return who + QObject::tr("starting");
  if (r.plannedGenerations <= 0) return who + QObject::tr("at generation %1").arg(r.generation);
  return who + QObject::tr("at generation %1 of %2").arg(r.generation).arg(r.plannedGenerations);
}

}  // namespace

StudyCellSummary summarizeCell(const StudyCellData& cell) {
  StudyCellSummary s;
  s.total = static_cast<int>(cell.runs.size());
  std::vector<double> finals, firstGoals;
  for (const StudyRunData& r : cell.runs) {
    s.hasGoal = s.hasGoal || r.hasGoal;
    if (r.state == StudyRunData::State::InProgress) s.inProgress.push_back(&r);
    if (r.state != StudyRunData::State::Finished) continue;
    ++s.finished;
    finals.push_back(r.finalBest);
    if (r.success) {
      ++s.successes;
      if (r.firstGoalGeneration) firstGoals.push_back(*r.firstGoalGeneration);
    }
  }
  s.finalCount = static_cast<int>(finals.size());
  std::tie(s.finalMean, s.finalSd) = meanAndSampleSd(finals);
  if (!firstGoals.empty()) s.medianFirstGoal = median(firstGoals);
  return s;
}

StudyCurve cellCurve(const StudyCellData& cell, StudyCurveKind kind) {
  std::map<int, std::vector<double>> byGeneration;
  StudyCurve curve;
  for (const StudyRunData& r : cell.runs) {
    if (r.generations.empty()) continue;
    ++curve.runs;
    for (const auto& g : r.generations)
      byGeneration[g.generation].push_back(kind == StudyCurveKind::Best ? g.best : g.mean);
  }
  for (const auto& [generation, values] : byGeneration) {
    const auto [mean, sd] = meanAndSampleSd(values);
    curve.generation.push_back(generation);
    curve.mean.push_back(mean);
    curve.sd.push_back(sd);
  }
  return curve;
}

/// What is open: the cells, their runs' files, and the title above the plot.
struct StudyView::Layout {
  QString title;
  QString tooltip;
  bool study = false;  ///< a study directory (else a list of databases)
  std::vector<std::string> factors;
  std::vector<CellLayout> cells;
};

/// The runs read so far, by file (only the scan running uses it).
struct StudyView::Cache {
  RunCache runs;
};

/// Where a scan on the thread pool posts its result; cleared when the view goes, so that a scan
/// outliving the view posts nothing.
struct StudyView::Mailbox {
  std::mutex mutex;
  StudyView* view = nullptr;
};

StudyView::StudyView(QWidget* parent) : QWidget(parent), mailbox_(std::make_shared<Mailbox>()) {
  mailbox_->view = this;
  title_ = new QLabel(tr("No study open: File ▸ Open study… opens a directory written by "
                         "\"recolab-cli study\"."),
                      this);
  title_->setWordWrap(true);
  title_->setTextFormat(Qt::PlainText);
  errorText_ = new QLabel(this);
  errorText_->setWordWrap(true);
  errorText_->setTextFormat(Qt::PlainText);
  errorText_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  errorText_->setStyleSheet(QStringLiteral("color: #b00020;"));
  errorText_->hide();

  curveChoice_ = new QComboBox(this);
  curveChoice_->addItem(tr("Best fitness"));
  curveChoice_->addItem(tr("Population mean fitness"));
  curveChoice_->setToolTip(
      tr("Each curve is the mean over the cell's runs at each generation, the band ±1 "
         "sample sd across those runs."));
  connect(curveChoice_, &QComboBox::currentIndexChanged, this, &StudyView::fillPlot);
  auto* controls = new QHBoxLayout;
  controls->addWidget(new QLabel(tr("Plot:"), this));
  controls->addWidget(curveChoice_);
  controls->addStretch(1);

  plot_ = new QCustomPlot(this);
  plotutil::styleInteractive(*plot_);
  // The legend at the top of its column (styleInteractive's), not spread over the plot's height.
  auto* side = new QCPLayoutGrid;
  plot_->plotLayout()->take(plot_->legend);
  plot_->plotLayout()->addElement(0, 1, side);
  side->addElement(0, 0, plot_->legend);
  side->addElement(1, 0, new QCPLayoutElement(plot_));
  side->setRowStretchFactor(0, 0.001);
  side->setAutoMargins(QCP::msNone);
  side->setMargins(QMargins(0, 0, 6, 0));  // the legend's frame clear of the widget's edge
  plot_->xAxis->setLabel(tr("generation"));
  auto ticker = QSharedPointer<QCPAxisTickerFixed>::create();  // generations are whole numbers
  ticker->setTickStep(1.0);
  ticker->setScaleStrategy(QCPAxisTickerFixed::ssMultiples);
  plot_->xAxis->setTicker(ticker);
  table_ = new QTableWidget(this);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);

  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(plot_);
  splitter->addWidget(table_);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  splitter->setSizes({kPlotHeight, kTableHeight});
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title_);
  layout->addWidget(errorText_);
  layout->addLayout(controls);
  layout->addWidget(splitter, 1);
  fillTable();

  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, [this] {
    if (isVisible()) refresh();
  });
  timer_->start(kRefreshMs);
}

StudyView::~StudyView() {
  const std::lock_guard lock(mailbox_->mutex);
  mailbox_->view = nullptr;
}

bool StudyView::openStudy(const QString& dir) {
  const fs::path directory = toPath(dir);
  const fs::path file = directory / "study.json";
  std::error_code ec;
  evolution::Study study;
  try {
    if (!fs::is_regular_file(file, ec))
      throw Error(directory.string() +
                  ": not a study directory (it has no study.json; \"recolab-cli "
                  "study STUDY.json -o DIR\" writes one)");
    study = evolution::loadStudy(file);
  } catch (const Error& e) {
    layout_.reset();
    ++ticket_;
    openErrors_ = {e.what()};
    snapshot_ = {};
    title_->setText(tr("Cannot open the study %1").arg(dir));
    showErrors();
    fillTable();
    fillPlot();
    return false;
  }

  auto layout = std::make_shared<Layout>();
  for (const auto& f : study.factors) layout->factors.push_back(f.name);
  // Each cell's levels, in the order of studyCells (the first factor varies slowest).
  std::vector<std::vector<std::string>> levels{{}};
  for (const auto& f : study.factors) {
    std::vector<std::vector<std::string>> next;
    for (const auto& prefix : levels)
      for (const auto& l : f.levels) {
        next.push_back(prefix);
        next.back().push_back(l.label);
      }
    levels = std::move(next);
  }
  const std::vector<std::string> names = evolution::studyCells(study);
  for (std::size_t i = 0; i < names.size(); ++i) {
    CellLayout cell{names[i], i < levels.size() ? levels[i] : std::vector<std::string>{}, {}};
    for (const std::uint64_t seed : study.seeds) {
      const std::string id = names[i] + "-s" + std::to_string(seed);
      cell.runs.push_back({"s" + std::to_string(seed), names[i], seed, directory / "runs" / (id + ".json"),
                           directory / "databases" / (id + ".db")});
    }
    layout->cells.push_back(std::move(cell));
  }
  layout->study = true;
  layout->title = tr("Study %1 — %2").arg(QString::fromStdString(study.name), QDir::toNativeSeparators(dir));
  layout->tooltip = QString::fromStdString(study.description);
  open(std::move(layout));
  return true;
}

void StudyView::openDatabases(const QStringList& files) {
  auto layout = std::make_shared<Layout>();
  std::set<std::string> names;
  for (const QString& f : files) {
    // Each database is a cell of its own, named by its stem (made unique: runs of several directories).
    const std::string stem = QFileInfo(f).completeBaseName().toStdString();
    std::string name = stem;
    for (int i = 2; !names.insert(name).second; ++i) name = stem + " (" + std::to_string(i) + ")";
    RunFiles run;
    run.label = name;
    run.database = toPath(f);
    layout->cells.push_back({name, {}, {run}});
  }
  layout->title = tr("%1 run databases compared").arg(files.size());
  layout->tooltip = files.join(QLatin1Char('\n'));
  open(std::move(layout));
}

void StudyView::open(std::shared_ptr<const Layout> layout) {
  layout_ = std::move(layout);
  cache_ = std::make_shared<Cache>();
  openErrors_.clear();
  ++ticket_;
  loaded_ = false;
  snapshot_ = {};
  snapshot_.factors = layout_->factors;
  title_->setText(layout_->title);
  title_->setToolTip(layout_->tooltip);
  showErrors();
  fillTable();
  fillPlot();
  refresh();
}

bool StudyView::loading() const {
  return layout_ && !loaded_;
}

void StudyView::refresh() {
  if (!layout_) return;
  if (scanning_) {  // one scan at a time; this one follows
    rescan_ = true;
    return;
  }
  scanning_ = true;
  QThreadPool::globalInstance()->start(
      [mailbox = mailbox_, layout = layout_, cache = cache_, ticket = ticket_] {
        StudySnapshot s;
        try {
          s = scan(layout->factors, layout->cells, cache->runs);
        } catch (const std::exception& e) {
          s.errors.emplace_back(e.what());
        }
        const std::lock_guard lock(mailbox->mutex);
        if (!mailbox->view) return;
        // Posted to the view: dropped by Qt should the view be deleted before it is delivered.
        StudyView* view = mailbox->view;
        QMetaObject::invokeMethod(
            view, [view, ticket, s] { view->apply(ticket, s); }, Qt::QueuedConnection);
      });
}

void StudyView::apply(int ticket, StudySnapshot snapshot) {
  scanning_ = false;
  if (ticket == ticket_) {
    const bool changed = !loaded_ || !(snapshot == snapshot_);
    loaded_ = true;
    if (changed) {
      snapshot_ = std::move(snapshot);
      showErrors();
      fillTable();
      fillPlot();
    }
    emit refreshed();
  }
  if (rescan_) {
    rescan_ = false;
    refresh();
  }
}

void StudyView::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  refresh();
}

QStringList StudyView::errors() const {
  QStringList out;
  for (const auto& e : openErrors_.empty() ? snapshot_.errors : openErrors_) out << QString::fromStdString(e);
  return out;
}

void StudyView::showErrors() {
  QStringList shown = errors();
  const qsizetype hidden = shown.size() - kMaxErrorsShown;
  if (hidden > 0) {
    shown = shown.mid(0, kMaxErrorsShown);
    shown << tr("… and %1 more").arg(hidden);
  }
  errorText_->setText(shown.join(QLatin1Char('\n')));
  errorText_->setVisible(!shown.isEmpty());
}

int StudyView::column(Column c) const {
  return 1 + static_cast<int>(snapshot_.factors.size()) + static_cast<int>(c);
}

void StudyView::fillTable() {
  const bool study = !layout_ || layout_->study;
  QStringList headers{study ? tr("cell") : tr("run database")};
  for (const auto& f : snapshot_.factors) headers << QString::fromStdString(f);
  headers << tr("runs finished") << tr("success") << tr("first goal (median gen.)")
          << tr("final best (mean ± sd)") << tr("in progress");
  table_->setColumnCount(static_cast<int>(headers.size()));
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(static_cast<int>(snapshot_.cells.size()));

  bool anyGoal = false;
  int finished = 0, total = 0, running = 0;
  for (int row = 0; row < table_->rowCount(); ++row) {
    const StudyCellData& cell = snapshot_.cells[static_cast<std::size_t>(row)];
    const StudyCellSummary s = summarizeCell(cell);
    anyGoal = anyGoal || s.hasGoal;
    finished += s.finished;
    total += s.total;
    running += static_cast<int>(s.inProgress.size());
    const auto put = [&](int col, const QString& text, Qt::Alignment align = Qt::AlignRight) {
      auto* item = new QTableWidgetItem(text);
      item->setTextAlignment(align | Qt::AlignVCenter);
      table_->setItem(row, col, item);
      return item;
    };
    // The cell's name carries its curve's colour.
    put(0, QString::fromStdString(cell.name), Qt::AlignLeft)
        ->setData(Qt::DecorationRole, plotutil::paletteColor(row));
    for (std::size_t f = 0; f < snapshot_.factors.size(); ++f)
      put(1 + static_cast<int>(f),
          f < cell.levels.size() ? QString::fromStdString(cell.levels[f]) : QString(), Qt::AlignLeft);
    put(column(Runs), QStringLiteral("%1/%2").arg(s.finished).arg(s.total));
    // Of the finished runs: none finished yet, nothing to count (a run in progress may still arrive).
    put(column(Success), s.hasGoal && s.finished > 0
                             ? QStringLiteral("%1/%2").arg(s.successes).arg(s.finished)
                             : QStringLiteral("—"));
    QString first = QStringLiteral("—");
    if (s.hasGoal && s.finished > 0)
      first = s.medianFirstGoal ? QString::number(*s.medianFirstGoal, 'g', 6) : tr("never");
    put(column(FirstGoal), first);
    QString final = QStringLiteral("—");
    if (s.finalCount == 1) final = fixed2(s.finalMean);
    if (s.finalCount > 1) final = QStringLiteral("%1 ± %2").arg(fixed2(s.finalMean), fixed2(s.finalSd));
    QStringList finals;
    for (const StudyRunData& r : cell.runs)
      if (r.state == StudyRunData::State::Finished)
        finals << QStringLiteral("%1: %2").arg(QString::fromStdString(r.label)).arg(r.finalBest, 0, 'g', 6);
    put(column(FinalBest), final)->setToolTip(finals.join(QLatin1Char('\n')));
    QStringList progress;
    for (const StudyRunData* r : s.inProgress) progress << progressText(*r, study);
    put(column(InProgress), progress.join(QStringLiteral(", ")), Qt::AlignLeft);
  }
  // Success and first goal only mean something for runs with a goal.
  table_->setColumnHidden(column(Success), !anyGoal && !snapshot_.cells.empty());
  table_->setColumnHidden(column(FirstGoal), !anyGoal && !snapshot_.cells.empty());
  table_->resizeColumnsToContents();
  if (layout_)
    title_->setText(tr("%1: %2 of %3 runs finished, %4 in progress")
                        .arg(layout_->title)
                        .arg(finished)
                        .arg(total)
                        .arg(running));
}

void StudyView::fillPlot() {
  plot_->clearGraphs();
  graphs_.clear();
  const auto kind = curveChoice_->currentIndex() == 1 ? StudyCurveKind::PopulationMean : StudyCurveKind::Best;
  plot_->yAxis->setLabel(kind == StudyCurveKind::Best ? tr("best fitness (mean ± sd over runs)")
                                                      : tr("population mean (mean ± sd over runs)"));
  for (std::size_t i = 0; i < snapshot_.cells.size(); ++i) {
    const StudyCellData& cell = snapshot_.cells[i];
    const StudyCurve curve = cellCurve(cell, kind);
    if (curve.generation.empty()) continue;
    const QColor colour = plotutil::paletteColor(static_cast<int>(i));
    QColor fill = colour;
    fill.setAlpha(kCellBandAlpha);
    // The band first, so that the line is drawn over it.
    const auto [high, low] = plotutil::addBand(*plot_, fill, QString());
    QCPGraph* line = plot_->addGraph();
    const QString name = QString::fromStdString(cell.name);
    line->setName(QStringLiteral("%1 (%2)").arg(name, runsText(curve.runs)));
    line->setPen(QPen(colour, 2));
    const QVector<double> x(curve.generation.begin(), curve.generation.end());
    QVector<double> mean(curve.mean.begin(), curve.mean.end()), upper = mean, lower = mean;
    for (qsizetype k = 0; k < mean.size(); ++k) {
      upper[k] += curve.sd[static_cast<std::size_t>(k)];
      lower[k] -= curve.sd[static_cast<std::size_t>(k)];
    }
    line->setData(x, mean, /*alreadySorted=*/true);
    high->setData(x, upper, true);
    low->setData(x, lower, true);
    graphs_[name] = {line, high, low};
  }
  plot_->legend->setVisible(!graphs_.empty());
  plotutil::rescaleWithMargin(*plot_);
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

QCPGraph* StudyView::curveGraph(const QString& cell) const {
  const auto it = graphs_.find(cell);
  return it == graphs_.end() ? nullptr : it->second.line;
}

std::pair<QCPGraph*, QCPGraph*> StudyView::bandGraphs(const QString& cell) const {
  const auto it = graphs_.find(cell);
  if (it == graphs_.end()) return {nullptr, nullptr};
  return {it->second.high, it->second.low};
}

}  // namespace recolab::widgets
