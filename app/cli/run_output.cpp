// SPDX-License-Identifier: GPL-3.0-or-later
// Shared JSON and CSV forms of a run's contents (run_output.hpp).

#include "run_output.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "recolab/common/error.hpp"

namespace recolab::cli {

Json generationJson(const evolution::GenerationStats& s) {
  return {{"generation", s.generation},
          {"best", s.best},
          {"mean", s.mean},
          {"stddev", s.stddev},
          {"worst", s.worst},
          {"diversity", s.diversity},
          {"inbreeding", s.inbreeding},
          {"evaluations", s.evaluations},
          {"invalid", s.invalid},
          {"seconds", s.seconds}};
}

std::string exactDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form, locale-independent
  return std::string(buf, r.ptr);
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

CsvWriter::CsvWriter(const std::string& file)
    : file_(file), out_(file.empty() ? stdout : std::fopen(file.c_str(), "w")) {
  if (!out_) throw Error(file + ": cannot write: " + std::strerror(errno));
}

CsvWriter::~CsvWriter() {
  if (out_ && out_ != stdout) std::fclose(out_);
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csvField(fields[i]);
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), out_);
  ++rows_;
}

long long CsvWriter::close() {
  const bool failed = std::ferror(out_) != 0 || std::fflush(out_) != 0;
  if (out_ != stdout) {
    const bool closeFailed = std::fclose(out_) != 0;
    out_ = nullptr;
    if (failed || closeFailed) throw Error(file_ + ": cannot write (disk full?)");
  } else if (failed) {
    throw Error("stdout: cannot write");
  }
  return rows_ - 1;  // less the header
}

void writeGenerationsCsv(CsvWriter& out, const std::vector<evolution::GenerationStats>& stats) {
  out.row({"generation", "best", "mean", "stddev", "worst", "diversity", "inbreeding", "evaluations",
           "invalid", "seconds"});
  for (const auto& s : stats)
    out.row({std::to_string(s.generation), exactDouble(s.best), exactDouble(s.mean), exactDouble(s.stddev),
             exactDouble(s.worst), exactDouble(s.diversity), exactDouble(s.inbreeding),
             std::to_string(s.evaluations), std::to_string(s.invalid), exactDouble(s.seconds)});
}

}  // namespace recolab::cli
