// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file External tools the export runs (OpenSCAD, make, avr-size): one way to start them and collect what
/// they print, without a shell.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace recolab::exporter {

/// The executable to use: `name` if it contains a '/' and is executable, else `name` looked up in $PATH;
/// nullopt when not found.
std::optional<std::filesystem::path> findExecutable(const std::string& name);

/// What a tool run gave.
struct ToolRun {
  int status = -1;     ///< exit status (-1: did not start or was killed)
  std::string output;  ///< standard output and error, interleaved
  bool ok() const { return status == 0; }
};

/// Runs `exe args...` in the directory `dir`, its output collected in `dir/log` (overwritten). Throws
/// Error only if no process can be started.
ToolRun runTool(const std::filesystem::path& exe, const std::vector<std::string>& args,
                const std::filesystem::path& dir, const std::string& log);

/// A fresh scratch directory under the system's temporary directory (`prefix`, the process id and a
/// counter), removed with everything in it by the destructor.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace recolab::exporter
