// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Cluster evaluation with OpenMPI. Rank 0 runs evolution and the run database; every other
/// rank is a worker that evaluates (and, with ReCoAl, trains) the robots it is sent. Scheduling is dynamic:
/// each worker holds at most `inFlight` tasks and gets the next robot as soon as it returns one, so long
/// learning evaluations do not hold up short ones. Results depend only on (experiment, robot, run seed): any
/// number of ranks gives the database the threaded executor gives.
///
/// A busy worker sends rank 0 a heartbeat at least every min(0.5 s, timeout / 4). One that holds tasks and
/// sends nothing (no result, no heartbeat) for `evaluationTimeout` seconds is declared lost: its tasks are
/// re-queued to the others (or evaluated on rank 0 when no worker is left) and the fact is logged. A worker
/// declared lost that answers after all is taken back; its results count (they depend only on robot and
/// seed). Results never block a worker, so it always hears rank 0's stop, and after a loss every rank leaves
/// without MPI_Finalize (which would wait for the dead rank). For a job to survive a dead rank, OpenMPI must
/// be told not to abort it (`mpirun --enable-recovery`); without that, mpirun ends the job and `recolab-cli
/// resume` continues from the last committed generation.

#include <functional>
#include <memory>
#include <string>

#include "recolab/evolution/executor.hpp"

namespace recolab::mpi {

struct MpiOptions {
  double evaluationTimeout = 60.0;  ///< s a worker holding tasks may stay silent before it is declared lost
  int inFlight = 1;                 ///< tasks sent ahead to each worker (≥ its thread count)
  int workerThreads = 1;            ///< threads each worker uses to evaluate its tasks
  std::function<void(const std::string&)> log;  ///< where events (lost workers, re-queues) are reported
};

/// Initialises MPI (once; thread level FUNNELED). Returns this process's rank.
int initialise(int* argc, char*** argv);
int rank();
int size();
/// Tells the workers to stop, then finalises MPI. Safe to call when MPI was never initialised.
void finalise();

/// The executor used on rank 0.
std::unique_ptr<evolution::Executor> makeMpiExecutor(const MpiOptions& options);

/// The loop run by ranks ≥ 1: receive experiments and robots, evaluate, send results, until told to stop.
/// Returns the number of robots evaluated.
int runWorker(const MpiOptions& options);

/// Benchmark helper: round-trip time (s) of an empty task message to each worker, averaged over `rounds`.
double measureMessageRoundTrip(int rounds);

}  // namespace recolab::mpi

namespace recolab::mpi {
/// Registers the "mpi" executor with evolution::makeExecutor, using `options` (thread count from the
/// factory's argument overrides workerThreads).
void registerMpiExecutor(const MpiOptions& options);
}  // namespace recolab::mpi
