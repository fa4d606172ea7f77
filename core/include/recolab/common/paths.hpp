// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Where ReCoLab finds its shipped data (arenas, presets, example robots) and the user's files.

#include <filesystem>
#include <string>
#include <vector>

namespace recolab {

/// Directories searched for shipped data, in order: $RECOLAB_DATA_DIR, the installed share directory
/// relative to the executable (../share/recolab), the configured install prefix, the source tree (unless
/// $RECOLAB_NO_SOURCE_DATA=1).
std::vector<std::filesystem::path> dataDirectories();

/// Finds a shipped data file, e.g. dataFile("arenas/open.json"); throws Error listing the places searched.
std::filesystem::path dataFile(const std::string& relative);

/// Resolves a name the user typed: an existing path as is, else a shipped file under `subdir` with
/// `extension` appended if missing (resolveData("open", "arenas", ".json")).
std::filesystem::path resolveData(const std::string& nameOrPath, const std::string& subdir,
                                  const std::string& extension);

/// $XDG_DATA_HOME/recolab or ~/.local/share/recolab (created on demand).
std::filesystem::path userDataDirectory();

/// The version string, e.g. "0.2.0".
const char* version();

}  // namespace recolab
