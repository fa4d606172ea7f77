// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Where tests find the source tree and where they write: no test framework needed, so both the GoogleTest
// binaries and the Qt Test programs (tests/widgets) use it.

#include <filesystem>
#include <string>

#include "support/sanitizer.hpp"

namespace recolab::test {

/// A fresh empty directory for one test, removed at the start of the next run. The asan.* variant of a test
/// has a directory of its own: ctest runs it beside the plain one, which would otherwise empty its files.
inline std::filesystem::path scratchDir(const std::string& name) {
  auto dir =
      std::filesystem::temp_directory_path() / (kUnderAsan ? "recolab-tests-asan" : "recolab-tests") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The source tree (for shipped arenas, presets, examples).
inline std::filesystem::path sourceDir() {
  return RECOLAB_SOURCE_DIR;
}

}  // namespace recolab::test
