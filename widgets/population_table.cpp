// SPDX-License-Identifier: GPL-3.0-or-later
#include "population_table.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "recolab/body/body.hpp"
#include "robot_selection.hpp"

namespace recolab::widgets {

namespace {

enum Column { kId, kBirth, kFitness, kParts, kMotors, kSensors, kStatus, kColumns };

// A cell that sorts by number, not by text.
QTableWidgetItem* numberItem(double value, const QString& text) {
  auto* item = new QTableWidgetItem;
  item->setData(Qt::DisplayRole, value);
  item->setData(Qt::ToolTipRole, text);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace

PopulationTable::PopulationTable(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  title_ = new QLabel(tr("Population"));
  layout->addWidget(title_);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setHorizontalHeaderLabels(
      {tr("id"), tr("generation"), tr("fitness"), tr("parts"), tr("motors"), tr("sensors"), tr("status")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSortingEnabled(true);
  layout->addWidget(table_);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const auto rows = table_->selectionModel()->selectedRows(kId);
    if (rows.isEmpty()) return;
    const quint64 id = rows.front().data(Qt::DisplayRole).toULongLong();
    if (id == selection_->robot()) return;
    selection_->select(id);
    emit robotSelected(id);
  });
  setSelection(new RobotSelection(this));
}

void PopulationTable::setSelection(RobotSelection* selection) {
  if (!selection || selection == selection_) return;
  if (selection_) disconnect(selection_, nullptr, this, nullptr);
  selection_ = selection;
  connect(selection_, &RobotSelection::changed, this, [this] { followSelection(); });
  followSelection();
}

quint64 PopulationTable::selectedRobot() const {
  return robot(selection_->robot()) ? selection_->robot() : 0;
}

void PopulationTable::followSelection() {
  const QSignalBlocker block(table_);  // following the selection is not a user selection
  const quint64 id = selection_->robot();
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, kId)->data(Qt::DisplayRole).toULongLong() == id) {
      table_->selectRow(row);
      table_->scrollToItem(table_->item(row, kId));
      return;
    }
  table_->clearSelection();
}

void PopulationTable::setPopulation(int generation, const std::vector<evolution::StoredRobot>& population) {
  population_ = population;
  title_->setText(
      tr("Population after generation %1 (%2 robots, best first)").arg(generation).arg(population.size()));
  {
    const QSignalBlocker block(table_);  // rebuilding is not a user selection
    table_->setSortingEnabled(false);
    table_->setRowCount(static_cast<int>(population.size()));
    for (int row = 0; row < static_cast<int>(population.size()); ++row) {
      const evolution::StoredRobot& r = population[static_cast<std::size_t>(row)];
      const body::BodyStats s = body::stats(r.robot.body);
      const double f = r.result.score.fitness;
      table_->setItem(row, kId, numberItem(static_cast<double>(r.robot.provenance.id), {}));
      table_->setItem(row, kBirth, numberItem(r.robot.provenance.generation, {}));
      table_->setItem(row, kFitness, numberItem(f, QString::number(f, 'g', 8)));
      table_->setItem(row, kParts, numberItem(s.parts, {}));
      table_->setItem(row, kMotors, numberItem(s.motors, {}));
      table_->setItem(row, kSensors, numberItem(s.sensors, {}));
      auto* status = new QTableWidgetItem(
          r.result.valid ? (r.result.score.reachedGoal ? tr("reached goal") : tr("ok"))
                         : tr("invalid: %1").arg(QString::fromStdString(r.result.invalidReason)));
      table_->setItem(row, kStatus, status);
    }
    table_->setSortingEnabled(true);
    table_->sortByColumn(kFitness, Qt::DescendingOrder);
  }
  followSelection();
}

void PopulationTable::clear() {
  population_.clear();
  const QSignalBlocker block(table_);
  table_->setRowCount(0);
  title_->setText(tr("Population"));
}

bool PopulationTable::selectRobot(quint64 id) {
  if (!robot(id)) return false;
  selection_->select(id);  // changed() highlights the row
  return true;
}

const evolution::StoredRobot* PopulationTable::robot(quint64 id) const {
  for (const auto& r : population_)
    if (r.robot.provenance.id == id) return &r;
  return nullptr;
}

}  // namespace recolab::widgets
