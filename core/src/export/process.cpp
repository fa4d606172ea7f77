// SPDX-License-Identifier: GPL-3.0-or-later
// Starting external tools: fork + exec in a directory, output to a log file, no shell.

#include "recolab/export/process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "recolab/common/error.hpp"

namespace recolab::exporter {

namespace {
std::atomic<int> scratchCounter{0};
}  // namespace

std::optional<std::filesystem::path> findExecutable(const std::string& name) {
  if (name.empty()) return std::nullopt;
  auto executable = [](const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return std::filesystem::path(name);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const auto candidate = std::filesystem::path(dir) / name;
    if (executable(candidate)) return candidate;
  }
  return std::nullopt;
}

ToolRun runTool(const std::filesystem::path& exe, const std::vector<std::string>& args,
                const std::filesystem::path& dir, const std::string& log) {
  const std::filesystem::path logFile = dir / log;
  std::vector<std::string> argv{exe.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  cargv.reserve(argv.size() + 1);
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error(exe.string() + ": cannot start a process");
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int fd = ::creat(logFile.c_str(), 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(exe.string() + ": lost the process");
  }
  ToolRun run;
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(logFile);
  std::stringstream s;
  s << in.rdbuf();
  run.output = s.str();
  return run;
}

ScratchDir::ScratchDir(const std::string& prefix) {
  path = std::filesystem::temp_directory_path() /
         (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(scratchCounter++));
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

}  // namespace recolab::exporter
