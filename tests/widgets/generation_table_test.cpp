// SPDX-License-Identifier: GPL-3.0-or-later
// The per-generation table of the main window: one row per generation in order, every column's number as
// stored (best, mean, σ and worst to 3 decimals, diversity to 3, ΔF to 4, evaluations with the invalid ones,
// the generation's wall time to 0.1 s), rows replaced by setHistory and appended live, read-only cells, and
// the ΔF column explained. ΔF is the thesis's Eq. 6.1 worked out by hand for μ = 40.

#include "generation_table.hpp"

#include <QHeaderView>
#include <QScrollBar>
#include <QTableWidget>
#include <QtTest>
#include <cmath>

using namespace recolab;
using recolab::widgets::GenerationTable;

namespace {

// ΔF = 1 − (1 − 1/(2N))^t (thesis Eq. 6.1) for N = μ = 40.
double inbreeding(int t) {
  return 1.0 - std::pow(1.0 - 1.0 / 80.0, t);
}

evolution::GenerationStats stats(int generation, double best, int evaluations, int invalid) {
  evolution::GenerationStats s;
  s.generation = generation;
  s.best = best;
  s.mean = best / 2;
  s.stddev = 0.125;
  s.worst = -1.0 / 3.0;
  s.diversity = 0.5626;
  s.inbreeding = inbreeding(generation);
  s.evaluations = evaluations;
  s.invalid = invalid;
  s.seconds = 12.34;
  return s;
}

QString cell(const GenerationTable& t, int row, int column) {
  return t.table()->item(row, column)->text();
}

}  // namespace

class GenerationTableTest : public QObject {
  Q_OBJECT
 private slots:
  void columnsShowTheStoredNumbers() {
    GenerationTable t;
    QCOMPARE(t.table()->columnCount(), 9);
    t.setHistory({stats(0, 1.23456, 40, 3), stats(10, 2.5, 40, 0)});
    QCOMPARE(t.rowCount(), 2);
    QCOMPARE(cell(t, 0, 0), QStringLiteral("0"));
    QCOMPARE(cell(t, 0, 1), QStringLiteral("1.235"));  // best, rounded
    QCOMPARE(cell(t, 0, 2), QStringLiteral("0.617"));  // mean 0.61728
    QCOMPARE(cell(t, 0, 3), QStringLiteral("0.125"));
    QCOMPARE(cell(t, 0, 4), QStringLiteral("-0.333"));
    QCOMPARE(cell(t, 0, 5), QStringLiteral("0.563"));
    QCOMPARE(cell(t, 0, 6), QStringLiteral("0.0000"));
    QCOMPARE(cell(t, 0, 7), QStringLiteral("40 (3)"));
    QCOMPARE(cell(t, 0, 8), QStringLiteral("12.3"));
    // 1 − (1 − 1/80)^10 = 1 − 0.88181… = 0.11819…
    QCOMPARE(cell(t, 1, 0), QStringLiteral("10"));
    QCOMPARE(cell(t, 1, 6), QStringLiteral("0.1182"));
    QCOMPARE(cell(t, 1, 7), QStringLiteral("40 (0)"));
  }

  void historyReplacesAndGenerationsAppend() {
    GenerationTable t;
    t.setHistory({stats(0, 1, 40, 0), stats(1, 2, 40, 0), stats(2, 3, 40, 0)});
    QCOMPARE(t.rowCount(), 3);
    t.setHistory({stats(0, 5, 40, 0)});  // a run opened anew: its history only
    QCOMPARE(t.rowCount(), 1);
    QCOMPARE(cell(t, 0, 1), QStringLiteral("5.000"));
    t.appendGeneration(stats(1, 6, 40, 1));  // live
    QCOMPARE(t.rowCount(), 2);
    QCOMPARE(cell(t, 1, 0), QStringLiteral("1"));
    QCOMPARE(cell(t, 1, 1), QStringLiteral("6.000"));
    t.clear();
    QCOMPARE(t.rowCount(), 0);
  }

  void theLatestGenerationIsInView() {
    GenerationTable t;
    t.resize(400, 150);
    t.show();
    QVERIFY(QTest::qWaitForWindowExposed(&t));
    for (int g = 0; g < 100; ++g) t.appendGeneration(stats(g, g, 40, 0));
    QCoreApplication::processEvents();
    QTableWidget* table = t.table();
    QVERIFY(table->verticalScrollBar()->maximum() > 0);  // more rows than fit
    const QRect last = table->visualItemRect(table->item(99, 0));
    QVERIFY2(table->viewport()->rect().intersects(last), "the newest row is scrolled out of view");
  }

  void cellsAreReadOnlyAndDeltaFIsExplained() {
    GenerationTable t;
    QCOMPARE(t.table()->editTriggers(), QAbstractItemView::NoEditTriggers);
    QCOMPARE(t.table()->horizontalHeaderItem(6)->text(), QStringLiteral("ΔF"));
    QVERIFY(t.table()->toolTip().contains(QStringLiteral("Eq. 6.1")));
  }
};

QTEST_MAIN(GenerationTableTest)
#include "generation_table_test.moc"
