// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// `--executor mpi` for evolve and resume: MPI start-up, the worker ranks' loop, and shut-down, kept out of
// the commands themselves. Every rank runs the same command line (mpirun -np N recolab-cli evolve ...); rank
// 0 runs the command, ranks >= 1 only evaluate.

#include <optional>
#include <string>
#include <vector>

namespace recolab::cli {

/// If `args` (after the command name) ask for the MPI executor, initialises MPI and registers the executor;
/// consumes the MPI-only option --eval-timeout S. On a worker rank runs the worker loop and returns its exit
/// code; on rank 0 (or without MPI) returns nullopt and the command runs as usual.
std::optional<int> startMpiIfRequested(const std::string& command, std::vector<std::string>& args, int* argc,
                                       char*** argv);
/// Shuts MPI down after the command on rank 0 (no-op if MPI was not started).
void stopMpi();

}  // namespace recolab::cli
