// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file The study compare view: the cells of one study side by side, live while the study runs. Above,
/// overlaid curves, one colour per cell: best fitness (or the population mean) per generation, the mean
/// over the cell's seeds with a ±1 sd band. Below, one row per cell: its factor levels, runs finished,
/// success, first generation to goal, final best fitness and the runs in progress. A finished run is read
/// from its summary (DIR/runs/RUN.json, docs/studies.md), an unfinished one from its run database
/// (read-only). Files are re-read on a worker thread, and only when they changed.

#include <QStringList>
#include <QWidget>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "recolab/evolution/run_store.hpp"

class QComboBox;
class QCPGraph;
class QCustomPlot;
class QLabel;
class QTableWidget;
class QTimer;

namespace recolab::widgets {

/// One run as last read: from its summary once finished, else from its database.
struct StudyRunData {
  enum class State { NotStarted, InProgress, Finished };
  std::string label;  ///< "s3" (its seed) in a study, the database's stem for a list of databases
  State state = State::NotStarted;
  std::vector<evolution::GenerationStats> generations;
  int generation = -1;         ///< last complete generation (-1: none yet)
  int plannedGenerations = 0;  ///< the experiment's /ea/generations (0: unknown)
  bool hasGoal = false;        ///< the experiment has a goal
  bool success = false;        ///< a robot reached the goal
  std::optional<int> firstGoalGeneration;
  double finalBest = 0;  ///< the last generation's best fitness
  bool operator==(const StudyRunData&) const = default;
};

/// One cell: its factor levels and its runs (one per seed, in study order).
struct StudyCellData {
  std::string name;
  std::vector<std::string> levels;  ///< one label per factor
  std::vector<StudyRunData> runs;
  bool operator==(const StudyCellData&) const = default;
};

/// Everything the view shows, as one scan of the files read it.
struct StudySnapshot {
  std::vector<std::string> factors;  ///< factor names (none for a list of databases)
  std::vector<StudyCellData> cells;
  std::vector<std::string> errors;  ///< "FILE: what is wrong", one per file that could not be read
  bool operator==(const StudySnapshot&) const = default;
};

/// What the table says of a cell (statistics over its finished runs).
struct StudyCellSummary {
  int finished = 0, total = 0;
  bool hasGoal = false;
  int successes = 0;
  std::optional<double> medianFirstGoal;  ///< over the successful runs
  int finalCount = 0;                     ///< finished runs with a final best
  double finalMean = 0, finalSd = 0;      ///< sample sd (0 for fewer than two runs)
  std::vector<const StudyRunData*> inProgress;
};
StudyCellSummary summarizeCell(const StudyCellData& cell);

/// Which value of each generation the curves plot.
enum class StudyCurveKind { Best, PopulationMean };

/// A cell's curve: at each generation any of its runs has, the mean and sample sd over those runs.
struct StudyCurve {
  std::vector<double> generation, mean, sd;
  int runs = 0;  ///< runs with at least one generation
};
StudyCurve cellCurve(const StudyCellData& cell, StudyCurveKind kind);

class StudyView : public QWidget {
  Q_OBJECT
 public:
  explicit StudyView(QWidget* parent = nullptr);
  ~StudyView() override;

  /// Opens a study directory (with DIR/study.json). False, with the error shown in the view, if `dir` is
  /// not one. The runs are read on a worker: refreshed() says when they are shown.
  bool openStudy(const QString& dir);
  /// Compares run databases, each as a cell of one run named by its file stem.
  void openDatabases(const QStringList& files);
  /// True from opening until the files have been read once.
  bool loading() const;

  /// Columns of the table (after the factor columns, which follow the cell's name).
  enum Column { Runs, Success, FirstGoal, FinalBest, InProgress, ColumnCount };
  /// The table column of `c` (the factor columns come first).
  int column(Column c) const;

  const StudySnapshot& snapshot() const { return snapshot_; }
  /// The errors shown (each names its file), empty when there are none.
  QStringList errors() const;
  /// For tests and the main window.
  QTableWidget* table() const { return table_; }
  QCustomPlot* plot() const { return plot_; }
  QComboBox* curveChoice() const { return curveChoice_; }
  /// The mean curve of `cell`, and its band's upper and lower edges; null while the cell has no data.
  QCPGraph* curveGraph(const QString& cell) const;
  std::pair<QCPGraph*, QCPGraph*> bandGraphs(const QString& cell) const;

 public slots:
  /// Re-reads what changed (summaries written, databases committed) on a worker thread; never blocks. Done
  /// every 2 s while the view is visible.
  void refresh();

 signals:
  /// A scan has been read and shown.
  void refreshed();

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  struct Layout;
  struct Cache;
  struct Mailbox;
  /// Starts over with `layout` (from a study file, or a list of databases) and reads it.
  void open(std::shared_ptr<const Layout> layout);
  void apply(int ticket, StudySnapshot snapshot);
  void showErrors();
  void fillTable();
  void fillPlot();

  QLabel* title_ = nullptr;
  QLabel* errorText_ = nullptr;
  QComboBox* curveChoice_ = nullptr;
  QCustomPlot* plot_ = nullptr;
  QTableWidget* table_ = nullptr;
  QTimer* timer_ = nullptr;

  std::shared_ptr<const Layout> layout_;  ///< what is open (null: nothing)
  std::shared_ptr<Cache> cache_;          ///< the runs read so far, by file; used by one scan at a time
  std::shared_ptr<Mailbox> mailbox_;      ///< where a scan posts its result
  std::vector<std::string> openErrors_;   ///< from opening (e.g. a broken study.json)
  StudySnapshot snapshot_;
  int ticket_ = 0;  ///< counts opens: a scan of an earlier open is dropped
  bool scanning_ = false, rescan_ = false, loaded_ = false;
  struct CellGraphs {
    QCPGraph *line = nullptr, *high = nullptr, *low = nullptr;
  };
  std::map<QString, CellGraphs> graphs_;
};

}  // namespace recolab::widgets
