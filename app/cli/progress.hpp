// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Progress of the long commands (evolve, resume, study, learn): a bar rewritten in place on a terminal,
// plain lines when piped, JSON Lines events on stderr for scripts (--progress json), or nothing.

#include <chrono>
#include <cstdio>
#include <string>

#include "cli.hpp"
#include "recolab/common/json.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {

enum class ProgressMode { Bar, Lines, Json, None };

/// Reads "--progress auto|bar|lines|json|none" (default auto: a bar when `terminal`, else lines).
ProgressMode progressOption(Args& args, bool terminal);

/// Where a long command reports its progress, in the chosen mode. Bars and lines go to `stream` (stdout
/// for evolve, resume and study, whose results are human-readable lines; stderr for learn, whose stdout may
/// be --json); JSON events always go to stderr, one object per line, flushed at once.
class ProgressReporter {
 public:
  ProgressReporter(ProgressMode mode, std::FILE* stream);

  ProgressMode mode() const { return mode_; }
  bool bar() const { return mode_ == ProgressMode::Bar; }
  bool lines() const { return mode_ == ProgressMode::Bar || mode_ == ProgressMode::Lines; }
  bool json() const { return mode_ == ProgressMode::Json; }

  /// Seconds since the reporter was made.
  double elapsed() const;
  /// Seconds left when `fraction` of the work is done (-1 when nothing is done yet).
  double eta(double fraction) const;

  /// Bar mode: rewrites the status line with `text` (nothing in the other modes).
  void status(const std::string& text);
  /// Bar and lines modes: one line (erasing the status line first).
  void line(const std::string& text);
  /// Json mode: `event` as one line on stderr, with "elapsedSeconds" added.
  void event(Json event);
  /// Bar mode: erases the status line.
  void clear();

 private:
  ProgressMode mode_;
  std::FILE* stream_;
  bool statusShown_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

/// "42s", "3m05s", "2h07m"; "?" for a negative or unknown time.
std::string formatDuration(double seconds);

/// "[#######.................]": `fraction` of a bar of `width` characters.
std::string progressBar(double fraction, int width = 24);

/// The "generation" event of evolve, resume and study: the generation's statistics under the names
/// `stats --json` gives them, "of" the last generation of the run.
Json generationEvent(const evolution::GenerationStats& stats, int of);

/// A JSON number for a time in seconds, null when unknown (negative).
Json secondsOrNull(double seconds);

}  // namespace recolab::cli
