// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/common/paths.hpp"

#include <unistd.h>

#include <cstdlib>

#include "recolab/common/error.hpp"

namespace recolab {

namespace fs = std::filesystem;

namespace {
fs::path executableDirectory() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p.parent_path();
}
}  // namespace

std::vector<fs::path> dataDirectories() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("RECOLAB_DATA_DIR"); env && *env) dirs.emplace_back(env);
  if (auto exe = executableDirectory(); !exe.empty()) dirs.push_back(exe.parent_path() / "share" / "recolab");
  dirs.emplace_back(RECOLAB_INSTALL_DATA_DIR);
  // RECOLAB_NO_SOURCE_DATA=1 hides the source tree, so tests can prove an installed copy is self-contained.
  const char* noSource = std::getenv("RECOLAB_NO_SOURCE_DATA");
  if (!(noSource && *noSource == '1')) dirs.emplace_back(RECOLAB_SOURCE_DATA_DIR);
  return dirs;
}

fs::path dataFile(const std::string& relative) {
  std::string searched;
  for (const auto& d : dataDirectories()) {
    std::error_code ec;
    if (fs::exists(d / relative, ec)) return d / relative;
    searched += " " + d.string();
  }
  throw Error(relative + ": not found in the data directories:" + searched);
}

fs::path resolveData(const std::string& nameOrPath, const std::string& subdir, const std::string& extension) {
  std::error_code ec;
  if (fs::exists(nameOrPath, ec)) return nameOrPath;
  std::string name = nameOrPath;
  if (!extension.empty() &&
      (name.size() < extension.size() ||
       name.compare(name.size() - extension.size(), extension.size(), extension) != 0)) {
    name += extension;
  }
  for (const auto& d : dataDirectories()) {
    if (fs::exists(d / subdir / name, ec)) return d / subdir / name;
  }
  throw Error(nameOrPath + ": no such file, and no shipped " + subdir + " entry of that name");
}

fs::path userDataDirectory() {
  fs::path base;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    base = fs::path(h) / ".local" / "share";
  } else {
    base = fs::temp_directory_path();
  }
  fs::path dir = base / "recolab";
  std::error_code ec;
  fs::create_directories(dir, ec);
  return dir;
}

const char* version() {
  return RECOLAB_VERSION;
}

}  // namespace recolab
