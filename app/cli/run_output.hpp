// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What several commands print about a run in the same form: a generation's statistics as JSON (stats
// --json, --progress json) and CSV tables (stats --csv, tables): RFC 4180 quoting, '.' decimals, doubles
// printed round-trip exact (the shortest text that reads back as the same double).

#include <cstdio>
#include <string>
#include <vector>

#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {

/// One generation's statistics with the names of the `generations` table: generation, best, mean,
/// stddev, worst, diversity, inbreeding, evaluations, invalid, seconds.
Json generationJson(const evolution::GenerationStats& s);

/// The shortest decimal text that reads back as exactly `v` ("0.1", "3", "1e-07"; "nan", "inf", "-inf").
std::string exactDouble(double v);

/// A CSV field: as it is, or in double quotes (inner quotes doubled) when it holds a comma, a quote or a
/// line break (RFC 4180).
std::string csvField(const std::string& text);

/// Writes CSV rows to a file (or stdout) and reports a failed write naming the file.
class CsvWriter {
 public:
  /// `file` empty: stdout.
  explicit CsvWriter(const std::string& file);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row of already formatted fields (quoted here when needed).
  void row(const std::vector<std::string>& fields);
  /// Flushes and closes; throws Error naming the file if anything failed. Returns the rows written.
  long long close();

 private:
  std::string file_;
  std::FILE* out_;
  long long rows_ = 0;
};

/// The `generations` table as CSV (header, then one row per generation), as stats --csv prints it.
void writeGenerationsCsv(CsvWriter& out, const std::vector<evolution::GenerationStats>& stats);

}  // namespace recolab::cli
