// SPDX-License-Identifier: GPL-3.0-or-later
// A run database (recolab/evolution/run_store.hpp; run_store_impl.hpp): the file itself: its schema, creating
// it and opening it (a foreign, damaged or newer file refused with the reason, a read-only one read as it
// is), the one writer allowed at a time, closing it as one self-contained file, and the meta table: the
// experiment as stored, the physics revision it was computed with and what that means now. The genomes'
// storage is in run_store_genomes.cpp, the robots and generations in run_store_robots.cpp.
#include "recolab/evolution/run_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <thread>

#include "recolab/sim/revisions.hpp"
#include "recolab/sim/simulation.hpp"
#include "run_store_impl.hpp"

namespace recolab::evolution {
namespace detail {
namespace {

// The command line of this process (for the writer lock), NULs turned into spaces.
std::string ownCommand() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!cmd.empty() && cmd.back() == '\0') cmd.pop_back();
  for (char& c : cmd)
    if (c == '\0' || c == '\n') c = ' ';
  constexpr std::size_t kMaxCommand = 300;
  if (cmd.size() > kMaxCommand) cmd = cmd.substr(0, kMaxCommand) + " ...";
  return cmd;
}

}  // namespace

// One writer per run database: an exclusive flock(2) on the sidecar file "RUN.db.lock", which holds the
// writer's PID and command line. The kernel drops the lock when the process ends in any way (exit, crash,
// kill -9), so a stale lock file never blocks anyone; a writer that closes the database removes it.
class WriterLock {
 public:
  static std::unique_ptr<WriterLock> acquire(const std::filesystem::path& db) {
    const std::string path = db.string() + ".lock";
    // Retried only when the file we locked was removed meanwhile by a writer that just finished.
    for (int attempt = 0;; ++attempt) {
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd < 0)
        throw Error(db.string() + ": cannot create the writer lock " + path + ": " + std::strerror(errno));
      if (!lockExclusive(fd)) {
        const int err = errno;
        const std::string holder = err == EWOULDBLOCK ? readHolder(fd) : std::string();
        ::close(fd);
        if (err != EWOULDBLOCK)
          throw Error(db.string() + ": cannot lock " + path + ": " + std::strerror(err));
        throw RunBeingWritten(
            db.string() + ": another process is writing this run database (" +
            (holder.empty() ? std::string("its PID is not recorded yet") : holder) +
            "); only one process may write a run at a time, and this one leaves it untouched");
      }
      struct stat locked {};
      struct stat named {};
      if (::fstat(fd, &locked) == 0 && ::stat(path.c_str(), &named) == 0 && locked.st_dev == named.st_dev &&
          locked.st_ino == named.st_ino) {
        const std::string text = "PID " + std::to_string(::getpid()) + ": " + ownCommand() + "\n";
        if (::ftruncate(fd, 0) == 0) {
          const ssize_t written = ::pwrite(fd, text.data(), text.size(), 0);
          (void)written;  // the lock holds without the description; contenders then say it is unknown
        }
        return std::unique_ptr<WriterLock>(new WriterLock(fd, path));
      }
      ::close(fd);
      if (attempt >= 100) throw Error(db.string() + ": cannot lock " + path + ": it keeps being replaced");
    }
  }
  /// What the process holding the lock on `db` wrote (see the class comment), or nothing if none holds it.
  /// Never creates, truncates or removes the lock file, and never waits: it takes a shared lock for an
  /// instant (a writer locking meanwhile retries, see lockExclusive).
  static std::optional<std::string> holder(const std::filesystem::path& db) {
    const std::string path = db.string() + ".lock";
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return std::nullopt;  // no lock file: nobody writes (or it cannot be told: not ours to say)
    std::optional<std::string> result;
    if (::flock(fd, LOCK_SH | LOCK_NB) == 0)
      ::flock(fd, LOCK_UN);
    else if (errno == EWOULDBLOCK)
      result = readHolder(fd, /*wait=*/false);
    ::close(fd);
    return result;
  }
  ~WriterLock() {
    ::unlink(path_.c_str());  // while still locked: a contender that opened it re-checks and retries
    ::close(fd_);
  }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  WriterLock(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  // What the holder wrote ("PID 1234: recolab-cli evolve ..."); it writes it just after locking.
  static std::string readHolder(int fd, bool wait = true) {
    for (int tries = 0; tries < (wait ? 20 : 1); ++tries) {
      char buf[512];
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      std::string text(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
      while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
      if (!text.empty()) return text;
      if (wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return {};
  }
  // LOCK_EX | LOCK_NB, tried again for a moment if it is refused: a viewer asking who writes the run
  // (holder()) holds a shared lock for an instant, and must not make a writer give up.
  static bool lockExclusive(int fd) {
    constexpr int kTries = 50;  // 10 ms apart: far longer than a probe holds its shared lock, even on a
                                // loaded machine; a second writer is refused after half a second
    for (int tries = 1;; ++tries) {
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return true;
      if (errno != EWOULDBLOCK || tries >= kTries) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  int fd_;
  std::string path_;
};

}  // namespace detail

using namespace detail;

namespace {

// The schema; documented column by column in docs/formats-rundb.md.
constexpr const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE robots(
  id INTEGER PRIMARY KEY,
  generation INTEGER NOT NULL,
  parents TEXT NOT NULL,
  operators TEXT NOT NULL,
  origin TEXT NOT NULL,
  genome BLOB NOT NULL,
  genome_base INTEGER,
  genome_depth INTEGER NOT NULL,
  fitness REAL NOT NULL,
  terms TEXT NOT NULL,
  reached_goal INTEGER NOT NULL,
  reach_time REAL NOT NULL,
  valid INTEGER NOT NULL,
  reason TEXT NOT NULL,
  fitness_before REAL,
  fitness_after REAL,
  learning INTEGER NOT NULL,
  learning_skipped INTEGER,
  learning_skip_reason TEXT,
  learning_valid INTEGER,
  learning_reason TEXT,
  episode_rewards BLOB,
  motors INTEGER,
  first_motors BLOB,
  last_motors BLOB,
  learned_brain TEXT,
  seconds REAL NOT NULL
);
CREATE TABLE robot_parents(child INTEGER NOT NULL, position INTEGER NOT NULL, parent INTEGER NOT NULL,
                           PRIMARY KEY(child, position));
CREATE INDEX robot_parents_by_parent ON robot_parents(parent);
CREATE TABLE populations(generation INTEGER NOT NULL, rank INTEGER NOT NULL, robot_id INTEGER NOT NULL,
                         PRIMARY KEY(generation, rank));
CREATE TABLE generations(generation INTEGER PRIMARY KEY, best REAL NOT NULL, mean REAL NOT NULL,
                         stddev REAL NOT NULL, worst REAL NOT NULL, diversity REAL NOT NULL,
                         inbreeding REAL NOT NULL, evaluations INTEGER NOT NULL, invalid INTEGER NOT NULL,
                         seconds REAL NOT NULL);
CREATE TABLE run_state(id INTEGER PRIMARY KEY CHECK (id = 1), generation INTEGER NOT NULL, rng TEXT NOT NULL,
                       next_robot_id INTEGER NOT NULL);
)sql";

// A path as an SQLite URI ("file:...?immutable=1"): '%', '?' and '#' are escaped.
std::string fileUri(const std::filesystem::path& file) {
  std::string uri = "file:";
  for (char c : std::filesystem::absolute(file).string()) {
    if (c == '%' || c == '?' || c == '#') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      uri += buf;
    } else {
      uri += c;
    }
  }
  return uri;
}

// Whether the first 100 bytes still look like an SQLite header with its first bytes damaged: the fixed
// payload fractions (64, 32, 32 at offsets 21..23) are in every SQLite 3 file.
bool looksLikeSqlite(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[100] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (in.gcount() < static_cast<std::streamsize>(sizeof h)) return false;
  return std::memcmp(h, "SQLite format 3", 16) == 0 || (h[21] == 64 && h[22] == 32 && h[23] == 32);
}

}  // namespace

RunStore::Impl::~Impl() {
  if (!db) return;
  // A closed run is one self-contained file: everything is copied into it and the WAL is given up
  // (without a WAL there is no -wal or -shm beside it). Should a reader still hold the file open, the
  // switch waits for it (busy timeout) and otherwise fails harmlessly: the main file is complete anyway.
  if (inWal) {
    checkpoint();
    sqlite3_exec(db, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
  }
  sqlite3_close_v2(db);
}

RunStore::RunStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunStore::RunStore(RunStore&&) noexcept = default;
RunStore& RunStore::operator=(RunStore&&) noexcept = default;
RunStore::~RunStore() = default;

RunStore RunStore::create(const std::filesystem::path& file, const Experiment& experiment, bool overwrite) {
  return create(file, experiment, overwrite, sim::kPhysicsRevision);
}

RunStore RunStore::create(const std::filesystem::path& file, const Experiment& experiment, bool overwrite,
                          int physicsRevision) {
  if (physicsRevision != sim::kPhysicsRevision &&
      (physicsRevision <= sim::kLastRecolab3Revision || physicsRevision > sim::kPhysicsRevision ||
       !sim::revisionStillComputed(physicsRevision, experiment.sim.engine)))
    throw Error(
        file.string() + ": cannot make a run of physics revision " + std::to_string(physicsRevision) +
        ": this build computes revision " + std::to_string(sim::kPhysicsRevision) +
        (physicsRevision < sim::kPhysicsRevision ? " and does not compute that one exactly any more" : ""));
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  // Before anything is removed: overwriting never deletes a run that another process is writing.
  impl->lock = WriterLock::acquire(file);
  if (std::filesystem::exists(file, ec)) {
    if (!overwrite)
      throw Error(file.string() + ": already exists (choose another file or allow overwriting)");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(file.string() + suffix, ec);
  }
  impl->openDb(SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  // Before WAL mode, so the id is in the main file's header at once (not only after a checkpoint).
  impl->exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
  impl->exec("PRAGMA journal_mode=WAL");
  // NORMAL is durable against process crashes (SIGKILL) in WAL mode; only a power loss may drop the last
  // generation, which resume then recomputes identically.
  impl->exec("PRAGMA synchronous=NORMAL");
  impl->inWal = true;
  impl->exec("BEGIN");
  impl->exec(kSchema);
  RunStore store(std::move(impl));
  store.setMeta("format", kRunFormat);
  store.setMeta("schema_version", std::to_string(kSchemaVersion));
  store.setMeta("experiment", toJson(experiment).dump());
  store.setMeta("physics_revision", std::to_string(physicsRevision));
  store.setMeta("status", "created");
  {
    Statement s(store.impl_->db,
                "INSERT INTO run_state(id, generation, rng, next_robot_id) VALUES (1, -1, '', 1)", file);
    s.run();
  }
  store.impl_->exec("COMMIT");
  store.impl_->checkpoint();
  return store;
}

namespace {

// Why a file that SQLite could not read as a run database is not one, from SQLite's result code.
[[noreturn]] void unreadable(const std::filesystem::path& file, const StoreError& e) {
  if (e.code() == SQLITE_NOTADB || e.code() == SQLITE_CORRUPT) {
    throw Error(file.string() + (looksLikeSqlite(file)
                                     ? ": damaged SQLite file (" + e.sqliteMessage() + ")"
                                     : ": not an SQLite file (or a damaged SQLite file whose "
                                       "header is gone), so not a ReCoLab run database"));
  }
  if (e.code() == SQLITE_ERROR) throw Error(file.string() + ": not a ReCoLab run database");
  throw Error(file.string() + ": cannot read the run database (" + e.sqliteMessage() + ")");
}

// What `PRAGMA quick_check` finds, its first five problems on one line ("ok" for an intact file).
std::string quickCheck(sqlite3* db, const std::filesystem::path& file) {
  Statement s(db, "PRAGMA quick_check(5)", file);
  std::string report;
  while (s.step()) {
    std::string line = s.text(0);
    if (const std::string prefix = "*** in database main ***\n"; line.rfind(prefix, 0) == 0)
      line = line.substr(prefix.size());
    for (char& c : line)
      if (c == '\n') c = ' ';
    report += (report.empty() ? "" : "; ") + line;
  }
  return report;
}

}  // namespace

RunStore RunStore::open(const std::filesystem::path& file, bool readOnly) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(file.string() + ": no such run database");
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->readOnly = readOnly;
  if (!readOnly) impl->lock = WriterLock::acquire(file);
  impl->openDb(readOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE);
  RunStore store(std::move(impl));
  std::optional<std::string> format;
  try {
    try {
      format = store.meta("format");
    } catch (const StoreError& e) {
      // A reader on storage it may not write (a read-only directory or mount, another user's files) cannot
      // create the -shm that a WAL database needs. Nobody can be writing there, so the file is read as it
      // is: a run's main file is complete at every committed generation.
      if (!readOnly || (e.code() != SQLITE_CANTOPEN && e.code() != SQLITE_READONLY)) throw;
      store.impl_->closeDb();
      store.impl_->openDb(SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, fileUri(file) + "?immutable=1");
      format = store.meta("format");
    }
  } catch (const StoreError& e) {
    unreadable(file, e);
  }
  if (format != kRunFormat) throw Error(file.string() + ": not a ReCoLab run database");
  const auto version = store.meta("schema_version");
  if (version == std::to_string(kSchemaVersion))
    store.impl_->schemaVersion = kSchemaVersion;
  else if (version == std::to_string(kTextGenomeSchemaVersion))
    store.impl_->schemaVersion = kTextGenomeSchemaVersion;
  else
    throw Error(file.string() + ": run database schema version " + version.value_or("?") +
                " is not supported (this build reads versions " + std::to_string(kTextGenomeSchemaVersion) +
                " and " + std::to_string(kSchemaVersion) + "; a newer ReCoLab wrote it?)");
  if (!readOnly) {
    // Never append to a damaged file: the generations written now would be as unreliable as the rest.
    std::string report;
    try {
      report = quickCheck(store.impl_->db, file);
    } catch (const StoreError& e) {
      report = e.sqliteMessage();
    }
    if (report != "ok")
      throw Error(file.string() + ": damaged SQLite file: the integrity check failed (" + printable(report) +
                  "); it is left as it is and not continued");
    store.impl_->exec("PRAGMA journal_mode=WAL");
    store.impl_->exec("PRAGMA synchronous=NORMAL");
    store.impl_->inWal = true;
  }
  store.impl_->recolab3Bodies = store.physicsRevision() <= sim::kLastRecolab3Revision;
  return store;
}

std::optional<std::string> RunStore::writerOf(const std::filesystem::path& file) {
  return WriterLock::holder(file);
}

const std::filesystem::path& RunStore::file() const {
  return impl_->file;
}

Experiment RunStore::experiment() const {
  const auto text = meta("experiment");
  if (!text) throw Error(impl_->file.string() + ": the run database holds no experiment");
  const Json j = parseJson(*text, impl_->file.string() + ": experiment");
  return storedExperimentFromJson(JsonCursor(j, impl_->file.string() + ": experiment"), physicsRevision(),
                                  impl_->recolab3Bodies);
}

void RunStore::setMeta(const std::string& key, const std::string& value) {
  if (impl_->readOnly) throw Error(impl_->file.string() + ": opened read-only");
  Statement s(
      impl_->db,
      "INSERT INTO meta(key, value) VALUES (?, ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value",
      impl_->file);
  s.bind(1, key).bind(2, value);
  s.run();
  impl_->checkpoint();
}

int RunStore::physicsRevision() const {
  const auto text = meta("physics_revision");
  if (!text) return 1;
  try {
    return std::stoi(*text);
  } catch (const std::exception&) {
    throw Error(impl_->file.string() + ": meta 'physics_revision' is not a number: '" + *text + "'");
  }
}

std::string RunStore::physicsNotice() const {
  const int stored = physicsRevision();
  if (stored == sim::kPhysicsRevision) return {};
  if (sim::revisionStillComputed(stored, experiment().sim.engine)) return {};
  return impl_->file.string() + ": computed with physics revision " + std::to_string(stored) +
         "; this build simulates revision " + std::to_string(sim::kPhysicsRevision) +
         ", so generations computed now (resuming) and replays of its robots will not match what the "
         "original build computed";
}

std::string RunStore::physicsNote() const {
  const int stored = physicsRevision();
  if (stored == sim::kPhysicsRevision || !physicsNotice().empty()) return {};
  return impl_->file.string() + ": computed with physics revision " + std::to_string(stored) +
         (stored == sim::kLastRecolab3Revision ? " (robots built with ReCoLab's earlier part layouts)" : "") +
         "; it resumes and replays on that revision's physics, exactly as computed (new runs use revision " +
         std::to_string(sim::kPhysicsRevision) + ")";
}

std::optional<std::string> RunStore::meta(const std::string& key) const {
  Statement s(impl_->db, "SELECT value FROM meta WHERE key = ?", impl_->file);
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

}  // namespace recolab::evolution