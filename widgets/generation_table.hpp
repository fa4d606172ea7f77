// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Per-generation statistics as a table: best/mean/worst fitness, measured diversity and the inbreeding
// coefficient ΔF (Eq. 6.1) side by side, evaluations and invalid robots.

#include <QWidget>
#include <vector>

#include "recolab/evolution/run_store.hpp"

class QTableWidget;

namespace recolab::widgets {

class GenerationTable : public QWidget {
  Q_OBJECT
 public:
  explicit GenerationTable(QWidget* parent = nullptr);
  void setHistory(const std::vector<evolution::GenerationStats>& history);
  void appendGeneration(const evolution::GenerationStats& stats);
  void clear();
  int rowCount() const;
  QTableWidget* table() const { return table_; }

 private:
  QTableWidget* table_ = nullptr;
};

}  // namespace recolab::widgets
