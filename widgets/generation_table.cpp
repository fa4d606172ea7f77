// SPDX-License-Identifier: GPL-3.0-or-later
#include "generation_table.hpp"

#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>

namespace recolab::widgets {

GenerationTable::GenerationTable(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_ = new QTableWidget(0, 9, this);
  table_->setHorizontalHeaderLabels({tr("gen"), tr("best"), tr("mean"), tr("σ"), tr("worst"), tr("diversity"),
                                     tr("ΔF"), tr("evals (invalid)"), tr("time [s]")});
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setToolTip(
      tr("ΔF = 1 − (1 − 1/(2N))^t, the inbreeding expected with N = μ after t generations "
         "(thesis Eq. 6.1), next to the diversity measured from the genomes."));
  layout->addWidget(table_);
}

void GenerationTable::setHistory(const std::vector<evolution::GenerationStats>& history) {
  clear();
  for (const auto& s : history) appendGeneration(s);
}

void GenerationTable::appendGeneration(const evolution::GenerationStats& s) {
  const int row = table_->rowCount();
  table_->insertRow(row);
  const auto put = [&](int col, const QString& text) {
    auto* item = new QTableWidgetItem(text);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, col, item);
  };
  put(0, QString::number(s.generation));
  put(1, QString::number(s.best, 'f', 3));
  put(2, QString::number(s.mean, 'f', 3));
  put(3, QString::number(s.stddev, 'f', 3));
  put(4, QString::number(s.worst, 'f', 3));
  put(5, QString::number(s.diversity, 'f', 3));
  put(6, QString::number(s.inbreeding, 'f', 4));
  put(7, QStringLiteral("%1 (%2)").arg(s.evaluations).arg(s.invalid));
  put(8, QString::number(s.seconds, 'f', 1));
  table_->scrollToBottom();
}

void GenerationTable::clear() {
  table_->setRowCount(0);
}

int GenerationTable::rowCount() const {
  return table_->rowCount();
}

}  // namespace recolab::widgets
