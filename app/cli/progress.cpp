// SPDX-License-Identifier: GPL-3.0-or-later
// The progress display shared by evolve, resume, study and learn (progress.hpp).

#include "progress.hpp"

#include <algorithm>

#include "run_output.hpp"

namespace recolab::cli {

ProgressMode progressOption(Args& args, bool terminal) {
  const std::string name = args.string("--progress", "auto");
  if (name == "auto") return terminal ? ProgressMode::Bar : ProgressMode::Lines;
  if (name == "bar") return ProgressMode::Bar;
  if (name == "lines") return ProgressMode::Lines;
  if (name == "json") return ProgressMode::Json;
  if (name == "none") return ProgressMode::None;
  throw UsageError("--progress: must be auto, bar, lines, json or none, got '" + name + "'");
}

ProgressReporter::ProgressReporter(ProgressMode mode, std::FILE* stream) : mode_(mode), stream_(stream) {}

double ProgressReporter::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

double ProgressReporter::eta(double fraction) const {
  if (!(fraction > 0)) return -1;
  const double e = elapsed();
  return std::max(0.0, e / std::min(fraction, 1.0) - e);
}

void ProgressReporter::status(const std::string& text) {
  if (!bar()) return;
  std::fflush(stdout);  // what the command printed through std::cout comes first
  std::fprintf(stream_, "\r\033[K%s", text.c_str());
  std::fflush(stream_);
  statusShown_ = true;
}

void ProgressReporter::line(const std::string& text) {
  if (!lines()) return;
  std::fflush(stdout);
  std::fprintf(stream_, "%s%s\n", statusShown_ ? "\r\033[K" : "", text.c_str());
  std::fflush(stream_);
  statusShown_ = false;
}

void ProgressReporter::event(Json event) {
  if (!json()) return;
  event["elapsedSeconds"] = elapsed();
  const std::string text = event.dump();
  std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressReporter::clear() {
  if (!statusShown_) return;
  std::fflush(stdout);
  std::fprintf(stream_, "\r\033[K");
  std::fflush(stream_);
  statusShown_ = false;
}

std::string formatDuration(double seconds) {
  if (!(seconds >= 0)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

std::string progressBar(double fraction, int width) {
  const int filled = std::clamp(static_cast<int>(fraction * width), 0, width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(static_cast<std::size_t>(width), '.');
  return "[" + bar + "]";
}

Json generationEvent(const evolution::GenerationStats& stats, int of) {
  Json j{{"event", "generation"}};
  j.update(generationJson(stats));
  j["of"] = of;
  return j;
}

Json secondsOrNull(double seconds) {
  return seconds >= 0 ? Json(seconds) : Json();
}

}  // namespace recolab::cli
