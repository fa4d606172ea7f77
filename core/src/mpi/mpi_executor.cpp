// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/mpi/mpi_executor.hpp"

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <list>
#include <map>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

#include "recolab/common/error.hpp"

namespace recolab::mpi {

namespace {

// Message tags. Payloads are UTF-8 JSON text (MPI_CHAR), so a message is self-describing and versionable.
enum Tag : int {
  kTagExperiment = 11,  ///< {"experiment": ..., "runSeed": n}
  kTagTask = 12,        ///< {"task": n, "robot": ...}
  kTagResult = 13,      ///< {"task": n, "result": ...}
  kTagStop = 14,        ///< empty
  kTagPing = 15,        ///< empty, answered with kTagPong
  kTagPong = 16,
  kTagHeartbeat = 17,  ///< empty; a worker holding tasks sends one regularly, so silence means it is gone
  kTagKeepalive = 18,  ///< empty; rank 0 sends one regularly to every live worker while it evaluates
};

// Payload of kTagStop after a rank was lost: MPI_Finalize would wait for the dead rank, so the worker leaves
// directly (everything is committed by rank 0 already).
constexpr std::string_view kStopAbandon = "abandon";

constexpr int kRoot = 0;
constexpr auto kIdlePoll = std::chrono::microseconds(200);
constexpr double kStopGrace = 2.0;  ///< s rank 0 waits for living workers to take their stop after a loss

bool gInitialised = false;
bool gWorkerLost = false;  // rank 0: some worker was declared lost during this job
bool gAbandon = false;     // worker: rank 0 asked it to leave without MPI_Finalize
bool gRootLost = false;    // worker: rank 0 fell silent, so it is gone; leave without MPI_Finalize, status 1

// How often a busy worker reports that it is alive: well inside the timeout that declares it lost.
double heartbeatInterval(double timeout) {
  return std::min(0.5, timeout / 4.0);
}

// How long an idle worker waits for a word from rank 0 before it concludes that rank 0 is gone (killed, or
// its node lost) and leaves: rank 0 sends keep-alives every heartbeat interval while it evaluates, and is
// silent between generations only while it selects, varies and commits (well under a second).
double rootSilenceLimit(double timeout) {
  return std::max(10.0, 4.0 * timeout);
}

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Receives the message whose envelope `status` describes (after a probe) as a string.
std::string receiveString(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

// A non-blocking send that owns its buffer until it completes (a dead peer must never block rank 0).
struct PendingSend {
  std::string buffer;
  MPI_Request request = MPI_REQUEST_NULL;
};

class SendQueue {
 public:
  void send(int dest, int tag, std::string text) {
    sends_.emplace_back();
    PendingSend& s = sends_.back();
    s.buffer = std::move(text);
    MPI_Isend(s.buffer.data(), static_cast<int>(s.buffer.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD,
              &s.request);
  }
  // Drops completed sends. Sends to a lost worker never complete and are kept (their buffers must stay
  // valid).
  void reap() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? sends_.erase(it) : std::next(it);
    }
  }

 private:
  std::list<PendingSend> sends_;
};

struct InFlight {
  std::uint64_t task;
  std::size_t index;
};

struct WorkerState {
  bool alive = true;
  std::string experimentKey;  // the experiment this worker currently holds
  std::vector<InFlight> tasks;
  Clock::time_point
      lastHeard;  // last message (result or heartbeat), or when it was last given work while idle
  Clock::time_point lastSent;  // last message rank 0 sent it (the keep-alives fill the gaps)
};

class MpiExecutor final : public evolution::Executor {
 public:
  explicit MpiExecutor(const MpiOptions& options)
      : options_(options), workers_(static_cast<std::size_t>(size())) {
    if (!workers_.empty()) workers_[kRoot].alive = false;  // rank 0 is not a worker
  }

  std::string name() const override { return "mpi"; }

  void evaluate(const evolution::Experiment& experiment, std::uint64_t runSeed,
                std::span<const robot::Robot> robots, std::span<evolution::EvaluationResult> results,
                const std::function<void(int, int)>& progress) override {
    const int total = static_cast<int>(robots.size());
    const std::string experimentText =
        Json{{"experiment", evolution::toJson(experiment)}, {"runSeed", runSeed}}.dump();

    std::deque<std::size_t> pending;
    for (std::size_t i = 0; i < robots.size(); ++i) pending.push_back(i);
    std::vector<bool> done(robots.size(), false);
    std::map<std::uint64_t, std::size_t> taskIndex;  // tasks of this batch still expected
    int finished = 0;

    while (finished < total) {
      evolution::RunControl* ctl = control();
      if (ctl && ctl->stop.load()) return;  // the evolver discards the unfinished generation
      const bool paused = ctl && ctl->pause.load();

      // Hand out work: each live worker holds up to inFlight tasks.
      for (std::size_t w = 1; w < workers_.size() && !paused; ++w) {
        WorkerState& ws = workers_[w];
        if (!ws.alive) continue;
        if (ws.experimentKey != experimentText && !pending.empty() && ws.tasks.empty()) {
          sends_.send(static_cast<int>(w), kTagExperiment, experimentText);
          ws.experimentKey = experimentText;
          ws.lastSent = Clock::now();
        }
        while (ws.experimentKey == experimentText && !pending.empty() &&
               static_cast<int>(ws.tasks.size()) < std::max(1, options_.inFlight)) {
          const std::size_t i = pending.front();
          pending.pop_front();
          if (done[i]) continue;  // re-queued, then answered by the worker thought lost
          const std::uint64_t task = nextTask_++;
          taskIndex[task] = i;
          if (ws.tasks.empty()) ws.lastHeard = Clock::now();
          ws.tasks.push_back({task, i});
          sends_.send(static_cast<int>(w), kTagTask,
                      Json{{"task", task}, {"robot", robot::toJson(robots[i])}}.dump());
          ws.lastSent = Clock::now();
        }
      }

      // No worker left: evaluate the rest here rather than give up.
      if (liveWorkers() == 0 && !pending.empty() && !paused) {
        log("no MPI worker left: rank 0 evaluates the remaining " + std::to_string(pending.size()) +
            " robot(s)");
        while (!pending.empty()) {
          const std::size_t i = pending.front();
          pending.pop_front();
          if (done[i]) continue;
          results[i] = evolution::evaluateRobot(experiment, robots[i], runSeed);
          done[i] = true;
          ++finished;
          if (progress) progress(finished, total);
        }
        continue;
      }

      // Collect results and heartbeats.
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        const std::string text = receiveString(status);
        const std::size_t w = static_cast<std::size_t>(status.MPI_SOURCE);
        if (w == kRoot || w >= workers_.size()) continue;
        WorkerState& ws = workers_[w];
        ws.lastHeard = Clock::now();
        if (!ws.alive) {
          // Slow, not dead: it answered after all. Whatever it returns is still valid (results depend only on
          // the robot and the seed), and it can take work again.
          ws.alive = true;
          log("MPI worker rank " + std::to_string(w) + " answered again: back in service");
        }
        if (status.MPI_TAG != kTagResult) continue;
        const Json j = parseJson(text, "MPI result from rank " + std::to_string(w));
        const std::uint64_t task = j.at("task").get<std::uint64_t>();
        std::erase_if(ws.tasks, [&](const InFlight& f) { return f.task == task; });
        auto it = taskIndex.find(task);
        if (it != taskIndex.end() && !done[it->second]) {
          results[it->second] = evolution::evaluationResultFromJson(JsonCursor(j.at("result"), "MPI result"));
          done[it->second] = true;
          ++finished;
          taskIndex.erase(it);
          if (progress) progress(finished, total);
        }
        continue;
      }

      // Lost workers: one that holds tasks and has said nothing (no result, no heartbeat) for the timeout
      // died or lost contact.
      for (std::size_t w = 1; w < workers_.size(); ++w) {
        WorkerState& ws = workers_[w];
        if (!ws.alive || ws.tasks.empty()) continue;
        if (secondsSince(ws.lastHeard) > options_.evaluationTimeout) {
          ws.alive = false;
          gWorkerLost = true;
          log("MPI worker rank " + std::to_string(w) + " silent for " +
              std::to_string(options_.evaluationTimeout) + " s: declared lost; re-queuing its " +
              std::to_string(ws.tasks.size()) + " robot(s)");
          for (const InFlight& f : ws.tasks) {
            if (!done[f.index]) pending.push_front(f.index);
          }
          // taskIndex keeps the old task numbers: should the worker answer after all, its results still
          // count.
          ws.tasks.clear();
        }
      }
      // Keep-alives: every live worker hears from rank 0 at least every heartbeat interval, so that workers
      // notice when rank 0 is gone (runWorker's watchdog).
      const double keepalive = heartbeatInterval(options_.evaluationTimeout);
      for (std::size_t w = 1; w < workers_.size(); ++w) {
        WorkerState& ws = workers_[w];
        if (!ws.alive || secondsSince(ws.lastSent) < keepalive) continue;
        sends_.send(static_cast<int>(w), kTagKeepalive, std::string());
        ws.lastSent = Clock::now();
      }
      sends_.reap();
      std::this_thread::sleep_for(kIdlePoll);
    }
    sends_.reap();
  }

 private:
  int liveWorkers() const {
    int n = 0;
    for (const auto& w : workers_) n += w.alive ? 1 : 0;
    return n;
  }
  void log(const std::string& message) const {
    if (options_.log)
      options_.log(message);
    else
      std::fprintf(stderr, "recolab mpi: %s\n", message.c_str());
  }

  MpiOptions options_;
  std::vector<WorkerState> workers_;
  SendQueue sends_;
  std::uint64_t nextTask_ = 1;
};

// The worker's evaluation pool: tasks in, result texts out; MPI stays on the main thread (FUNNELED).
class WorkerPool {
 public:
  explicit WorkerPool(int threads) {
    for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { loop(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void submit(std::shared_ptr<const evolution::Experiment> experiment, std::uint64_t runSeed,
              std::uint64_t task, robot::Robot robot) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back({std::move(experiment), runSeed, task, std::move(robot)});
    }
    cv_.notify_one();
  }
  bool popResult(std::string& out) {
    std::lock_guard lock(mutex_);
    if (results_.empty()) return false;
    out = std::move(results_.front());
    results_.pop_front();
    return true;
  }
  int evaluated() const {
    std::lock_guard lock(mutex_);
    return evaluated_;
  }

 private:
  struct Job {
    std::shared_ptr<const evolution::Experiment> experiment;
    std::uint64_t runSeed;
    std::uint64_t task;
    robot::Robot robot;
  };
  void loop() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return quit_ || !queue_.empty(); });
        if (quit_ && queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      const auto result = evolution::evaluateRobot(*job.experiment, job.robot, job.runSeed);
      std::string text = Json{{"task", job.task}, {"result", evolution::toJson(result)}}.dump();
      std::lock_guard lock(mutex_);
      results_.push_back(std::move(text));
      ++evaluated_;
    }
  }
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  std::deque<std::string> results_;
  std::vector<std::thread> threads_;
  bool quit_ = false;
  int evaluated_ = 0;
};

}  // namespace

int initialise(int* argc, char*** argv) {
  int already = 0;
  MPI_Initialized(&already);
  if (!already) {
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) throw Error("MPI: the library does not support MPI_THREAD_FUNNELED");
    // Errors are returned, not fatal: a dead peer must not take rank 0 down with it.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  }
  gInitialised = true;
  return rank();
}

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void finalise() {
  if (!gInitialised) return;
  gInitialised = false;
  if (rank() == kRoot) {
    const std::string payload = gWorkerLost ? std::string(kStopAbandon) : std::string();
    std::vector<MPI_Request> requests;
    for (int w = 1; w < size(); ++w) {
      MPI_Request r;
      MPI_Isend(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, w, kTagStop, MPI_COMM_WORLD, &r);
      requests.push_back(r);
    }
    if (gWorkerLost) {
      // The stop to a dead rank never completes; give the living ones a moment to take theirs, then leave
      // without MPI_Finalize (it would wait for the dead rank). Everything is committed already.
      const auto start = Clock::now();
      int complete = 0;
      while (secondsSince(start) < kStopGrace && !complete) {
        MPI_Testall(static_cast<int>(requests.size()), requests.data(), &complete, MPI_STATUSES_IGNORE);
        std::this_thread::sleep_for(kIdlePoll);
      }
      std::fflush(nullptr);
      _exit(0);
    }
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  } else if (gAbandon || gRootLost) {
    std::fflush(nullptr);
    _exit(gRootLost ? 1 : 0);
  }
  MPI_Finalize();
}

std::unique_ptr<evolution::Executor> makeMpiExecutor(const MpiOptions& options) {
  return std::make_unique<MpiExecutor>(options);
}

int runWorker(const MpiOptions& options) {
  WorkerPool pool(options.workerThreads);
  SendQueue sends;  // results go out without blocking: the worker must keep hearing rank 0 (stop) meanwhile
  std::shared_ptr<const evolution::Experiment> experiment;
  std::uint64_t runSeed = 0;
  int submitted = 0;
  const double heartbeat = heartbeatInterval(options.evaluationTimeout);
  const double rootSilence = rootSilenceLimit(options.evaluationTimeout);
  Clock::time_point lastSent = Clock::now();
  Clock::time_point lastFromRoot = Clock::now();
  for (;;) {
    // Send finished results first, so rank 0 can hand out the next robot.
    std::string result;
    while (pool.popResult(result)) {
      sends.send(kRoot, kTagResult, std::move(result));
      lastSent = Clock::now();
    }
    if (submitted > pool.evaluated() && secondsSince(lastSent) >= heartbeat) {
      sends.send(kRoot, kTagHeartbeat, std::string());
      lastSent = Clock::now();
    }
    sends.reap();
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(kRoot, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      // Idle, and nothing from rank 0 for far longer than its keep-alives allow: it is gone (killed, say,
      // under --enable-recovery, which keeps the job alive). Leave rather than wait for ever.
      if (submitted == pool.evaluated() && secondsSince(lastFromRoot) > rootSilence) {
        std::fprintf(stderr,
                     "recolab-cli mpi: worker rank %d: no word from rank 0 for %.0f s: rank 0 is gone; "
                     "leaving\n",
                     rank(), secondsSince(lastFromRoot));
        gRootLost = true;
        return pool.evaluated();
      }
      std::this_thread::sleep_for(kIdlePoll);
      continue;
    }
    lastFromRoot = Clock::now();
    const std::string text = receiveString(status);
    switch (status.MPI_TAG) {
      case kTagStop:
        gAbandon = text == kStopAbandon;
        return pool.evaluated();
      case kTagPing:
        MPI_Send(nullptr, 0, MPI_CHAR, kRoot, kTagPong, MPI_COMM_WORLD);
        break;
      case kTagExperiment: {
        const Json j = parseJson(text, "MPI experiment");
        experiment = std::make_shared<const evolution::Experiment>(
            evolution::experimentFromJson(JsonCursor(j.at("experiment"), "MPI experiment")));
        runSeed = j.at("runSeed").get<std::uint64_t>();
        break;
      }
      case kTagTask: {
        if (!experiment) throw Error("MPI worker: task received before the experiment");
        const Json j = parseJson(text, "MPI task");
        pool.submit(experiment, runSeed, j.at("task").get<std::uint64_t>(),
                    robot::robotFromJson(JsonCursor(j.at("robot"), "MPI task")));
        if (submitted == pool.evaluated()) lastSent = Clock::now();  // busy from now on
        ++submitted;
        break;
      }
      default:
        break;
    }
  }
}

double measureMessageRoundTrip(int rounds) {
  if (size() < 2 || rank() != kRoot) return 0.0;
  const auto start = Clock::now();
  for (int r = 0; r < rounds; ++r) {
    for (int w = 1; w < size(); ++w) {
      MPI_Send(nullptr, 0, MPI_CHAR, w, kTagPing, MPI_COMM_WORLD);
      MPI_Recv(nullptr, 0, MPI_CHAR, w, kTagPong, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  }
  return secondsSince(start) / (rounds * (size() - 1));
}

}  // namespace recolab::mpi

namespace recolab::mpi {
void registerMpiExecutor(const MpiOptions& options) {
  evolution::registerExecutor("mpi", [options](int threads) {
    MpiOptions o = options;
    if (threads > 0) o.workerThreads = threads;
    o.inFlight = std::max(o.inFlight, o.workerThreads);
    return makeMpiExecutor(o);
  });
}
}  // namespace recolab::mpi
