// SPDX-License-Identifier: GPL-3.0-or-later
#include "mpi_support.hpp"

#include <algorithm>
#include <iostream>
#include <limits>

#include "cli.hpp"

#ifdef RECOLAB_HAVE_MPI
#include "recolab/common/range.hpp"
#include "recolab/mpi/mpi_executor.hpp"
#endif

namespace recolab::cli {

namespace {
[[maybe_unused]] bool gStarted = false;  // used only with RECOLAB_HAVE_MPI

bool wantsMpi(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--executor=mpi") return true;
    if (args[i] == "--executor" && i + 1 < args.size() && args[i + 1] == "mpi") return true;
  }
  return false;
}

// Removes "--eval-timeout S" (or "--eval-timeout=S") and returns S.
std::optional<double> takeTimeout(std::vector<std::string>& args) {
  std::optional<double> value;
  for (std::size_t i = 0; i < args.size();) {
    std::string text;
    std::size_t n = 0;
    if (args[i] == "--eval-timeout") {
      if (i + 1 >= args.size()) throw UsageError("--eval-timeout: needs a value in seconds");
      text = args[i + 1];
      n = 2;
    } else if (args[i].rfind("--eval-timeout=", 0) == 0) {
      text = args[i].substr(15);
      n = 1;
    } else {
      ++i;
      continue;
    }
    value = parseNumber("--eval-timeout", text);
    if (!(*value > 0))
      throw UsageError(
          "--eval-timeout: " +
          ValueRange{0.0, std::numeric_limits<double>::infinity(), true}.problem(*value, false, "s"));
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + n));
  }
  return value;
}

[[maybe_unused]] int threadsOption(const std::vector<std::string>& args) {  // with RECOLAB_HAVE_MPI
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--threads") {
      try {
        return std::max(1, std::stoi(args[i + 1]));
      } catch (const std::exception&) {
        return 1;
      }
    }
  }
  return 1;
}
}  // namespace

std::optional<int> startMpiIfRequested(const std::string& command, std::vector<std::string>& args, int* argc,
                                       char*** argv) {
  const bool benchMpi = command == "bench" && !args.empty() && args.front() == "mpi";
  if (command != "evolve" && command != "resume" && command != "study" && !benchMpi) return std::nullopt;
  const auto timeout = takeTimeout(args);
  if (!benchMpi && !wantsMpi(args)) {
    if (timeout) throw UsageError("--eval-timeout: only meaningful with --executor mpi");
    return std::nullopt;
  }
#ifdef RECOLAB_HAVE_MPI
  mpi::MpiOptions options;
  if (timeout) options.evaluationTimeout = *timeout;
  options.workerThreads = threadsOption(args);
  options.inFlight = options.workerThreads;
  const int rank = mpi::initialise(argc, argv);
  gStarted = true;
  if (rank != 0) {
    const int evaluated = mpi::runWorker(options);
    (void)evaluated;
    mpi::finalise();
    gStarted = false;
    return 0;
  }
  options.log = [](const std::string& m) { std::cerr << "recolab-cli mpi: " << m << std::endl; };
  mpi::registerMpiExecutor(options);
  std::cerr << "recolab-cli: MPI executor with " << (mpi::size() - 1) << " worker rank(s)" << std::endl;
  return std::nullopt;
#else
  (void)argc;
  (void)argv;
  return std::nullopt;  // makeExecutor("mpi") reports that this build has no MPI
#endif
}

void stopMpi() {
#ifdef RECOLAB_HAVE_MPI
  if (gStarted) mpi::finalise();
  gStarted = false;
#endif
}

}  // namespace recolab::cli
