// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Scanning a study's runs (for StudyView, on a worker thread): where each run's files are, the runs read so
// far (re-read only when their files change), and one scan of every run: a finished run from its summary
// (DIR/runs/RUN.json, docs/studies.md), an unfinished one from its run database (read-only).

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "study_view.hpp"

namespace recolab::widgets::studyscan {

/// Where one run's files are, and how to tell it is finished.
struct RunFiles {
  std::string label;  ///< StudyRunData::label
  std::string cell;   ///< a study's cell (a summary must name it); empty for a list of databases
  std::uint64_t seed = 0;
  std::filesystem::path summary;   ///< empty for a list of databases
  std::filesystem::path database;  ///< may not exist (a run not started, or finished on another machine)
};

struct CellLayout {
  std::string name;
  std::vector<std::string> levels;
  std::vector<RunFiles> runs;
};

/// What identifies one version of a file: its modification time and size.
struct FileStamp {
  std::filesystem::file_time_type time{};
  std::uintmax_t size = 0;
  bool operator==(const FileStamp&) const = default;
};

/// A run as read from one file, with the versions of the files it was read from.
struct CachedRun {
  std::vector<FileStamp> stamps;
  StudyRunData data;
};
using RunCache = std::map<std::filesystem::path, CachedRun>;

/// Reads every run of `cells` (on a worker thread).
StudySnapshot scan(const std::vector<std::string>& factors, const std::vector<CellLayout>& cells,
                   RunCache& cache);

}  // namespace recolab::widgets::studyscan
