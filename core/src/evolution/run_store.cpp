// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/evolution/run_store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <list>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <unordered_map>

#include "recolab/common/error.hpp"
#include "recolab/sim/revisions.hpp"
#include "recolab/sim/simulation.hpp"

namespace recolab::evolution {

namespace {
// Whether a stored robot's JSON names its body model (robots stored from revision 4 on may).
bool namesBodyModel(const Json& robotJson) {
  return robotJson.contains("body") && robotJson.at("body").is_object() &&
         robotJson.at("body").contains("model");
}
}  // namespace

namespace {

constexpr const char* kFormat = "recolab-run";
// Schema version 2 stores each genome compressed (zlib), against its first parent's genome where it can;
// version 1 (every run written before 23 December 2026) stores it as JSON text. This build writes version 2
// and reads both; a resumed version-1 run stays version 1 (text genomes), so the build that wrote it can
// still read it. Builds before version 2 refuse a version-2 file with "schema version 2 is not supported".
constexpr int kSchemaVersion = 2;
constexpr int kTextGenomeSchemaVersion = 1;
// A genome is stored against its first parent's only while that parent's chain of such genomes is shorter
// than this; otherwise it is a keyframe (compressed alone). Reading a genome decompresses at most this many.
constexpr int kKeyframeInterval = 16;
// Decoded genome texts kept for reading chains and for the next generation's parents (about 2,000 genomes
// of the default preset's size).
constexpr std::size_t kGenomeCacheBytes = std::size_t{8} << 20;
// A genome that decompresses to more than this is taken to be damaged.
constexpr std::size_t kMaxGenomeBytes = std::size_t{1} << 30;
// SQLite's application id (header bytes 68-71, big-endian): "RCoL". It lets file managers recognise a run
// database by its content (the application/x-recolab-run MIME type); runs written before 0.2.0 have 0.
constexpr int kApplicationId = 0x52436F4C;
constexpr int kBusyTimeoutMs = 10000;  // a viewer and the evolver may touch the file at the same time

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

constexpr const char* kRobotColumns =
    "r.id, r.genome, r.fitness, r.terms, r.reached_goal, r.reach_time, r.valid, r.reason, r.fitness_before, "
    "r.learning, r.learning_skipped, r.learning_skip_reason, r.learning_valid, r.learning_reason, "
    "r.episode_rewards, r.motors, r.first_motors, r.last_motors, r.learned_brain, r.seconds";
// The columns that decode a stored genome, after kRobotColumns (version 1 has neither: text genomes).
constexpr const char* kGenomeBaseColumns = ", r.genome_base, r.genome_depth";
constexpr const char* kNoGenomeBaseColumns = ", NULL, 0";

// An SQLite failure, with SQLite's primary result code (SQLITE_NOTADB, SQLITE_CANTOPEN, ...) so that
// opening can tell a damaged file from a foreign one or from storage it may not write.
class StoreError : public Error {
 public:
  StoreError(const std::string& message, int code, std::string sqliteMessage)
      : Error(message), code_(code), sqliteMessage_(std::move(sqliteMessage)) {}
  int code() const { return code_; }
  const std::string& sqliteMessage() const { return sqliteMessage_; }

 private:
  int code_;
  std::string sqliteMessage_;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::filesystem::path& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, int v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, std::uint64_t v) {
    return check(sqlite3_bind_int64(stmt_, i, static_cast<std::int64_t>(v)));
  }
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Statement& bind(int i, bool v) { return check(sqlite3_bind_int(stmt_, i, v ? 1 : 0)); }
  Statement& bind(int i, const std::string& v) {
    return check(sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Statement& bindNull(int i) { return check(sqlite3_bind_null(stmt_, i)); }
  Statement& bindBlob(int i, const std::string& v) {
    return check(sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  // float32 arrays are stored as raw little-endian IEEE-754 (x86/ARM are little-endian).
  Statement& bindFloats(int i, const std::vector<float>& v) {
    return check(
        sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size() * sizeof(float)), SQLITE_TRANSIENT));
  }

  /// Steps; true while a row is available.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
  }
  void run() {
    while (step()) {
    }
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  bool isNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
  /// SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL: the stored value's own type.
  int type(int c) const { return sqlite3_column_type(stmt_, c); }
  std::string blob(int c) const {
    const void* p = sqlite3_column_blob(stmt_, c);
    return p ? std::string(static_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
             : std::string();
  }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(stmt_, c);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
             : std::string();
  }
  std::vector<float> floats(int c) const {
    const int n = sqlite3_column_bytes(stmt_, c);
    std::vector<float> v(static_cast<std::size_t>(n) / sizeof(float));
    if (!v.empty()) std::memcpy(v.data(), sqlite3_column_blob(stmt_, c), v.size() * sizeof(float));
    return v;
  }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
    return *this;
  }
  [[noreturn]] void fail(const char* what) const {
    throw StoreError(file_.string() + ": run database " + what + " failed: " + sqlite3_errmsg(db_),
                     sqlite3_errcode(db_) & 0xff, sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::filesystem::path file_;
};

Json idsToJson(const std::vector<std::uint64_t>& ids) {
  Json a = Json::array();
  for (auto id : ids) a.push_back(id);
  return a;
}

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
        throw Error(db.string() + ": another process is writing this run database (" +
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

// Control characters (e.g. the NUL bytes of a damaged row) made visible in a message.
std::string printable(const std::string& text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\n') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// A genome as zlib compresses it (RFC 1950, level 9, 32 KB window; the output depends only on the input,
// the dictionary and the zlib version), with `dictionary` as zlib's preset dictionary unless it is null
// (zlib uses the dictionary's last 32 KB).
std::string deflateGenome(const std::string& text, const std::string* dictionary) {
  z_stream z{};
  if (deflateInit2(&z, 9, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw Error("run database: zlib cannot compress a genome (out of memory?)");
  std::string out;
  int rc = Z_OK;
  if (dictionary)
    rc = deflateSetDictionary(&z, reinterpret_cast<const Bytef*>(dictionary->data()),
                              static_cast<uInt>(dictionary->size()));
  if (rc == Z_OK) {
    out.resize(deflateBound(&z, static_cast<uLong>(text.size())));
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
    z.avail_in = static_cast<uInt>(text.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
  }
  deflateEnd(&z);
  if (rc != Z_STREAM_END)
    throw Error("run database: zlib failed to compress a genome (" + std::to_string(rc) + ")");
  return out;
}

// The text of a genome stored by deflateGenome; `dictionary` is what it was compressed against (null for a
// keyframe). A stream that is cut, altered, followed by other bytes, or needs another dictionary than the
// one given is an Error saying which.
std::string inflateGenome(const std::string& blob, const std::string* dictionary) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw Error("zlib cannot decompress (out of memory?)");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(blob.data()));
  z.avail_in = static_cast<uInt>(blob.size());
  std::string out;
  std::string why;
  bool usedDictionary = false;
  for (;;) {
    if (out.size() - z.total_out < 4096) {
      if (out.size() >= kMaxGenomeBytes) {
        why = "it decompresses to more than " + std::to_string(kMaxGenomeBytes >> 20) + " MB";
        break;
      }
      out.resize(std::max<std::size_t>(2 * out.size(), 4 * blob.size() + 4096));
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
    z.avail_out = static_cast<uInt>(out.size() - z.total_out);
    const int rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_NEED_DICT) {
      if (!dictionary) {
        why = "it was compressed against another genome, but its row names none";
        break;
      }
      if (inflateSetDictionary(&z, reinterpret_cast<const Bytef*>(dictionary->data()),
                               static_cast<uInt>(dictionary->size())) != Z_OK) {
        why = "it was compressed against another genome than its base robot's";
        break;
      }
      usedDictionary = true;
      continue;
    }
    if (rc == Z_STREAM_END) {
      if (z.avail_in != 0)
        why = std::to_string(z.avail_in) + " bytes follow its compressed data";
      else if (dictionary && !usedDictionary)
        why = "its row names a base robot, but it was compressed alone";
      break;
    }
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && z.avail_in == 0) {
      why = "its compressed data is cut short";
      break;
    }
    why =
        "it does not decompress (zlib: " + (z.msg ? std::string(z.msg) : "error " + std::to_string(rc)) + ")";
    break;
  }
  const std::size_t produced = z.total_out;
  inflateEnd(&z);
  if (!why.empty()) throw Error(why);
  out.resize(produced);
  return out;
}

// Decoded genome texts by robot id, least recently used dropped first beyond kGenomeCacheBytes.
class GenomeCache {
 public:
  struct Entry {
    std::string text;
    int depth = 0;  ///< genome_depth of the robot's row: 0 for a keyframe (or a text genome)
  };
  /// The cached entry (now the most recently used), or null. Valid until the next put.
  const Entry* find(std::uint64_t id) {
    const auto it = index_.find(id);
    if (it == index_.end()) return nullptr;
    order_.splice(order_.begin(), order_, it->second);
    return &it->second->second;
  }
  void put(std::uint64_t id, std::string text, int depth) {
    if (const auto it = index_.find(id); it != index_.end()) {
      bytes_ -= it->second->second.text.capacity();
      order_.erase(it->second);
      index_.erase(it);
    }
    text.shrink_to_fit();  // decompression and dump() leave up to twice the text's size allocated
    bytes_ += text.capacity();
    order_.emplace_front(id, Entry{std::move(text), depth});
    index_[id] = order_.begin();
    while (bytes_ > kGenomeCacheBytes && order_.size() > 1) {
      bytes_ -= order_.back().second.text.capacity();
      index_.erase(order_.back().first);
      order_.pop_back();
    }
  }

 private:
  std::list<std::pair<std::uint64_t, Entry>> order_;
  std::unordered_map<std::uint64_t, std::list<std::pair<std::uint64_t, Entry>>::iterator> index_;
  std::size_t bytes_ = 0;
};

// One robot's genome as its row holds it.
struct StoredGenome {
  std::uint64_t id = 0;
  int type = SQLITE_NULL;  ///< SQLITE_TEXT: JSON (schema version 1); SQLITE_BLOB: zlib
  std::string bytes;
  std::optional<std::uint64_t> base;  ///< the robot whose genome is the dictionary (null: a keyframe)
  int depth = 0;
};

}  // namespace

bool GenerationStats::operator==(const GenerationStats& o) const {
  return generation == o.generation && best == o.best && mean == o.mean && stddev == o.stddev &&
         worst == o.worst && diversity == o.diversity && inbreeding == o.inbreeding &&
         evaluations == o.evaluations && invalid == o.invalid;
}

struct RunStore::Impl {
  sqlite3* db = nullptr;
  std::filesystem::path file;
  bool readOnly = false;
  /// Computed before the RoboGen build (physics revision 3 or earlier): its bodies are Recolab3 bodies.
  bool recolab3Bodies = false;
  /// Held by a store opened for writing, from before the file is touched until after it is closed.
  std::unique_ptr<WriterLock> lock;
  /// Set once a store opened for writing has put the file in WAL mode (a file refused on opening, e.g. a
  /// damaged one, is closed untouched).
  bool inWal = false;
  /// meta "schema_version": 1 stores genomes as JSON text (and is kept so when resumed), 2 compressed.
  int schemaVersion = kSchemaVersion;
  /// Decoded genomes: the chains read recently, and the last committed robots (the next parents).
  mutable GenomeCache genomeCache;
  mutable std::mutex genomeMutex;  ///< guards genomeCache (a store may be read from several threads)

  ~Impl() {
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

  /// Copies every committed page from the WAL into the main file, so that the file alone holds the run as
  /// of the last commit (it may be copied, moved or read without its -wal). FULL waits (busy timeout) for
  /// readers still on an older snapshot; should one outlast it, the next commit copies the rest. The WAL is
  /// then rewound by the next write, so it stays about one generation long.
  void checkpoint() {
    if (!sqlite3_get_autocommit(db)) return;  // inside a transaction: its commit checkpoints
    int logFrames = 0, copiedFrames = 0;
    sqlite3_wal_checkpoint_v2(db, nullptr, SQLITE_CHECKPOINT_FULL, &logFrames, &copiedFrames);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file.string() + ": " + what + (db ? std::string(": ") + sqlite3_errmsg(db) : std::string()));
  }

  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw Error(file.string() + ": run database: " + msg);
    }
  }

  void openDb(int flags, const std::string& name) {
    if (sqlite3_open_v2(name.c_str(), &db, flags, nullptr) != SQLITE_OK) fail("cannot open run database");
    sqlite3_busy_timeout(db, kBusyTimeoutMs);
  }
  void openDb(int flags) { openDb(flags, file.string()); }
  void closeDb() {
    sqlite3_close_v2(db);
    db = nullptr;
  }

  bool compressesGenomes() const { return schemaVersion != kTextGenomeSchemaVersion; }
  std::string genomeColumns() const {
    return compressesGenomes() ? kGenomeBaseColumns : kNoGenomeBaseColumns;
  }

  /// The genome of a row selected as (..., id at c0, genome at c0 + 1, ..., genome_base, genome_depth at
  /// baseColumn and baseColumn + 1).
  static StoredGenome storedGenome(const Statement& s, int c0, int baseColumn) {
    StoredGenome g;
    g.id = static_cast<std::uint64_t>(s.integer(c0));
    g.type = s.type(c0 + 1);
    g.bytes = g.type == SQLITE_TEXT ? s.text(c0 + 1) : s.blob(c0 + 1);
    if (!s.isNull(baseColumn)) g.base = static_cast<std::uint64_t>(s.integer(baseColumn));
    g.depth = static_cast<int>(s.integer(baseColumn + 1));
    return g;
  }

  std::optional<StoredGenome> loadGenome(std::uint64_t id) const {
    Statement s(db, "SELECT r.id, r.genome" + genomeColumns() + " FROM robots r WHERE r.id = ?", file);
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return storedGenome(s, 0, 2);
  }

  /// The genome JSON text of a stored robot exactly as it was written: a text row as it is, a compressed
  /// one decompressed against its base robot's text (decoded the same way, down to a keyframe or a cached
  /// text). An Error naming the robot if it, or a genome it is stored against, is damaged.
  std::string genomeText(const StoredGenome& g) const {
    const std::lock_guard<std::mutex> lock(genomeMutex);
    if (const auto* e = genomeCache.find(g.id)) return e->text;
    const std::string name = file.string() + ": robot " + std::to_string(g.id);
    std::vector<StoredGenome> chain{g};  // the robot, then its bases down to a cached or self-contained one
    std::optional<std::string> dictionary;
    while (chain.back().type == SQLITE_BLOB && chain.back().base) {
      const std::uint64_t base = *chain.back().base;
      const std::string of =
          chain.size() == 1 ? std::string() : " (robot " + std::to_string(chain.back().id) + ")";
      if (base >= chain.back().id)
        throw Error(name + ": its stored genome is damaged (the genome it is stored against" + of +
                    " is robot " + std::to_string(base) + ", not an earlier robot)");
      if (const auto* e = genomeCache.find(base)) {
        dictionary = e->text;
        break;
      }
      auto next = loadGenome(base);
      if (!next)
        throw Error(name + ": its stored genome is damaged (it is stored against robot " +
                    std::to_string(base) + of + ", which is not in the database)");
      chain.push_back(std::move(*next));
    }
    std::string text;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      try {
        if (it->type == SQLITE_TEXT)
          text = it->bytes;
        else if (it->type == SQLITE_BLOB)
          text = inflateGenome(it->bytes, it->base ? &*dictionary : nullptr);
        else
          throw Error("it is neither JSON text nor compressed data");
      } catch (const Error& e) {
        const std::string why = printable(e.what());
        throw Error(name + ": its stored genome is damaged (" +
                    (it->id == g.id ? why
                                    : "robot " + std::to_string(it->id) +
                                          ", whose genome it is stored against: " + why) +
                    ")");
      }
      genomeCache.put(it->id, text, it->depth);
      dictionary = text;
    }
    return text;
  }

  /// A stored robot's genome text and depth (from `batch`, the robots of the commit under way, first), or
  /// nothing if it is not stored.
  std::optional<GenomeCache::Entry> genomeEntry(
      std::uint64_t id, const std::map<std::uint64_t, GenomeCache::Entry>& batch) const {
    if (const auto it = batch.find(id); it != batch.end()) return it->second;
    {
      const std::lock_guard<std::mutex> lock(genomeMutex);
      if (const auto* e = genomeCache.find(id)) return *e;
    }
    const auto g = loadGenome(id);
    if (!g) return std::nullopt;
    return GenomeCache::Entry{genomeText(*g), g->depth};
  }

  StoredRobot readRobot(const Statement& s, int c0, int baseColumn) const {
    StoredRobot r;
    const std::string genome = genomeText(storedGenome(s, c0, baseColumn));
    const std::string name = file.string() + ": robot " + std::to_string(s.integer(c0));
    Json j;
    try {
      j = parseJson(genome, "genome");
      r.robot = robot::robotFromJson(JsonCursor(j, "genome"));
    } catch (const std::exception& e) {
      throw Error(name + ": its stored genome is damaged (" + printable(e.what()) + ")");
    }
    if (recolab3Bodies && !namesBodyModel(j)) r.robot.body.model = body::BodyModel::Recolab3;
    auto& e = r.result;
    e.robotId = static_cast<std::uint64_t>(s.integer(c0));
    e.score.fitness = s.real(c0 + 2);
    const Json terms = parseJson(s.text(c0 + 3), file.string() + ": terms");
    e.score.terms = termsFromJson(JsonCursor(terms, file.string() + ": terms"));
    e.score.reachedGoal = s.integer(c0 + 4) != 0;
    e.score.reachTime = s.real(c0 + 5);
    e.valid = s.integer(c0 + 6) != 0;
    e.invalidReason = s.text(c0 + 7);
    if (!s.isNull(c0 + 8)) e.fitnessBeforeLearning = s.real(c0 + 8);
    if (s.integer(c0 + 9) != 0) {
      learning::LearningResult l;
      l.skipped = s.integer(c0 + 10) != 0;
      l.skipReason = s.text(c0 + 11);
      l.valid = s.integer(c0 + 12) != 0;
      l.invalidReason = s.text(c0 + 13);
      l.episodeRewards = s.floats(c0 + 14);
      l.motors = static_cast<int>(s.integer(c0 + 15));
      l.firstEpisodeMotors = s.floats(c0 + 16);
      l.lastEpisodeMotors = s.floats(c0 + 17);
      const Json b = parseJson(s.text(c0 + 18), file.string() + ": learned brain");
      l.learned = brain::brainFromJson(JsonCursor(b, file.string() + ": learned brain"));
      e.learning = std::move(l);
    }
    e.seconds = s.real(c0 + 19);
    return r;
  }

  /// Calls `visit` with each robot `clause` selects, one at a time.
  void visitRobots(const std::string& clause, std::int64_t arg, bool bindArg,
                   const std::function<void(StoredRobot&&)>& visit) const {
    Statement s(db, std::string("SELECT ") + kRobotColumns + genomeColumns() + " FROM " + clause, file);
    if (bindArg) s.bind(1, arg);
    while (s.step()) visit(readRobot(s, 0, 20));
  }

  std::vector<StoredRobot> robotsWhere(const std::string& clause, std::int64_t arg, bool bindArg) const {
    std::vector<StoredRobot> out;
    visitRobots(clause, arg, bindArg, [&](StoredRobot&& r) { out.push_back(std::move(r)); });
    return out;
  }
};

RunStore::RunStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunStore::RunStore(RunStore&&) noexcept = default;
RunStore& RunStore::operator=(RunStore&&) noexcept = default;
RunStore::~RunStore() = default;

RunStore RunStore::create(const std::filesystem::path& file, const Experiment& experiment, bool overwrite) {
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
  store.setMeta("format", kFormat);
  store.setMeta("schema_version", std::to_string(kSchemaVersion));
  store.setMeta("experiment", toJson(experiment).dump());
  store.setMeta("physics_revision", std::to_string(sim::kPhysicsRevision));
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
  if (format != kFormat) throw Error(file.string() + ": not a ReCoLab run database");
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
  Experiment e = experimentFromJson(JsonCursor(j, impl_->file.string() + ": experiment"));
  const bool recolab3 = impl_->recolab3Bodies;
  const Json none = Json::object();
  const auto member = [&](const char* key) -> const Json& {
    return j.is_object() && j.contains(key) && j.at(key).is_object() ? j.at(key) : none;
  };
  sim::applyRevision(e.sim, member("sim"), physicsRevision(), recolab3);
  // Experiments stored before the body model was a setting (revision 3 and earlier) built Recolab3 bodies.
  if (!member("body").contains("model") && recolab3) e.body.model = body::BodyModel::Recolab3;
  // Experiments stored by ReCoLab 0.2.0 and earlier counted the core among the initial parts.
  if (!member("body").contains("initialPartsIncludeCore")) e.body.initialPartsIncludeCore = true;
  return e;
}

RunState RunStore::state() const {
  RunState st;
  {
    Statement s(impl_->db, "SELECT generation, rng, next_robot_id FROM run_state WHERE id = 1", impl_->file);
    if (!s.step()) impl_->fail("run state missing");
    st.generation = static_cast<int>(s.integer(0));
    st.rngState = s.text(1);
    st.nextRobotId = static_cast<std::uint64_t>(s.integer(2));
  }
  if (st.generation >= 0) {
    Statement s(impl_->db, "SELECT robot_id FROM populations WHERE generation = ? ORDER BY rank",
                impl_->file);
    s.bind(1, st.generation);
    while (s.step()) st.population.push_back(static_cast<std::uint64_t>(s.integer(0)));
  }
  return st;
}

void RunStore::commitGeneration(const std::vector<StoredRobot>& newRobots, const GenerationStats& stats,
                                const RunState& state) {
  if (impl_->readOnly) throw Error(impl_->file.string() + ": opened read-only");
  const RunState previous = this->state();
  if (state.generation != previous.generation + 1 || stats.generation != state.generation)
    throw Error(impl_->file.string() + ": generation " + std::to_string(state.generation) +
                " does not follow the last committed generation " + std::to_string(previous.generation));
  sqlite3* db = impl_->db;
  const auto& file = impl_->file;
  impl_->exec("BEGIN IMMEDIATE");
  try {
    const bool compress = impl_->compressesGenomes();
    Statement ins(
        db,
        std::string("INSERT INTO robots(id, generation, parents, operators, origin, genome, fitness, "
                    "terms, reached_goal, reach_time, valid, reason, fitness_before, fitness_after, "
                    "learning, learning_skipped, learning_skip_reason, learning_valid, "
                    "learning_reason, episode_rewards, motors, first_motors, last_motors, "
                    "learned_brain, seconds") +
            (compress ? ", genome_base, genome_depth" : "") +
            ") VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?" + (compress ? ",?,?" : "") + ")",
        file);
    Statement par(db, "INSERT INTO robot_parents(child, position, parent) VALUES (?,?,?)", file);
    std::map<std::uint64_t, GenomeCache::Entry> batch;  // genome texts of this commit (cached once committed)
    for (const auto& sr : newRobots) {
      const auto& p = sr.robot.provenance;
      const auto& r = sr.result;
      Json ops = Json::array();
      for (const auto& o : p.operators) ops.push_back(o);
      ins.bind(1, p.id).bind(2, p.generation).bind(3, idsToJson(p.parents).dump()).bind(4, ops.dump());
      Json genome = robot::toJson(sr.robot);
      // A revision-3 run's genomes stay as that revision wrote them: the run implies their body model.
      if (impl_->recolab3Bodies && genome["body"].is_object()) genome["body"].erase("model");
      std::string text = genome.dump();
      ins.bind(5, p.origin).bind(7, r.score.fitness);
      if (compress) {
        // Against the first parent's stored genome while its chain is short enough, else alone (a
        // keyframe); checked to read back before it is stored.
        std::optional<GenomeCache::Entry> parent;
        if (!p.parents.empty()) parent = impl_->genomeEntry(p.parents.front(), batch);
        const bool delta = parent && parent->depth + 1 < kKeyframeInterval;
        const std::string* dictionary = delta ? &parent->text : nullptr;
        const std::string blob = deflateGenome(text, dictionary);
        if (inflateGenome(blob, dictionary) != text)
          throw Error(file.string() + ": robot " + std::to_string(p.id) +
                      ": its compressed genome does not read back as written (zlib fault); not stored");
        const int depth = delta ? parent->depth + 1 : 0;
        ins.bindBlob(6, blob).bind(27, depth);
        if (delta)
          ins.bind(26, p.parents.front());
        else
          ins.bindNull(26);
        batch[p.id] = GenomeCache::Entry{std::move(text), depth};
      } else {
        ins.bind(6, text);
      }
      ins.bind(8, termsToJson(r.score.terms).dump()).bind(9, r.score.reachedGoal).bind(10, r.score.reachTime);
      ins.bind(11, r.valid).bind(12, r.invalidReason);
      if (r.fitnessBeforeLearning) {
        ins.bind(13, *r.fitnessBeforeLearning).bind(14, r.score.fitness);
      } else {
        ins.bindNull(13).bindNull(14);
      }
      if (r.learning) {
        const auto& l = *r.learning;
        ins.bind(15, 1)
            .bind(16, l.skipped)
            .bind(17, l.skipReason)
            .bind(18, l.valid)
            .bind(19, l.invalidReason);
        ins.bindFloats(20, l.episodeRewards).bind(21, l.motors).bindFloats(22, l.firstEpisodeMotors);
        ins.bindFloats(23, l.lastEpisodeMotors).bind(24, brain::toJson(l.learned).dump());
      } else {
        ins.bind(15, 0);
        for (int c = 16; c <= 24; ++c) ins.bindNull(c);
      }
      ins.bind(25, r.seconds);
      ins.run();
      for (std::size_t k = 0; k < p.parents.size(); ++k) {
        par.bind(1, p.id).bind(2, static_cast<int>(k)).bind(3, p.parents[k]);
        par.run();
      }
    }
    Statement pop(db, "INSERT INTO populations(generation, rank, robot_id) VALUES (?,?,?)", file);
    for (std::size_t k = 0; k < state.population.size(); ++k) {
      pop.bind(1, state.generation).bind(2, static_cast<int>(k)).bind(3, state.population[k]);
      pop.run();
    }
    Statement gen(
        db,
        "INSERT INTO generations(generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, "
        "invalid, seconds) VALUES (?,?,?,?,?,?,?,?,?,?)",
        file);
    gen.bind(1, stats.generation)
        .bind(2, stats.best)
        .bind(3, stats.mean)
        .bind(4, stats.stddev)
        .bind(5, stats.worst);
    gen.bind(6, stats.diversity).bind(7, stats.inbreeding).bind(8, stats.evaluations).bind(9, stats.invalid);
    gen.bind(10, stats.seconds);
    gen.run();
    Statement st(db, "UPDATE run_state SET generation = ?, rng = ?, next_robot_id = ? WHERE id = 1", file);
    st.bind(1, state.generation).bind(2, state.rngState).bind(3, state.nextRobotId);
    st.run();
    impl_->exec("COMMIT");
    // The next generation's parents are among these (and the population read before): no re-decoding.
    const std::lock_guard<std::mutex> lock(impl_->genomeMutex);
    for (auto& [id, entry] : batch) impl_->genomeCache.put(id, std::move(entry.text), entry.depth);
  } catch (...) {
    if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl_->checkpoint();
}

std::optional<StoredRobot> RunStore::robot(std::uint64_t id) const {
  auto v = impl_->robotsWhere("robots r WHERE r.id = ?", static_cast<std::int64_t>(id), true);
  if (v.empty()) return std::nullopt;
  return std::move(v.front());
}

std::vector<StoredRobot> RunStore::population(int generation) const {
  return impl_->robotsWhere(
      "populations p JOIN robots r ON r.id = p.robot_id WHERE p.generation = ? ORDER BY p.rank", generation,
      true);
}

std::map<int, std::uint64_t> RunStore::bestIds() const {
  Statement s(impl_->db, "SELECT generation, robot_id FROM populations WHERE rank = 0", impl_->file);
  std::map<int, std::uint64_t> out;
  while (s.step()) out[static_cast<int>(s.integer(0))] = static_cast<std::uint64_t>(s.integer(1));
  return out;
}

std::optional<int> RunStore::firstGoalGeneration() const {
  Statement s(impl_->db, "SELECT COUNT(*), MIN(generation) FROM robots WHERE reached_goal = 1", impl_->file);
  if (!s.step() || s.integer(0) == 0) return std::nullopt;
  return static_cast<int>(s.integer(1));
}

std::vector<GenerationStats> RunStore::stats() const {
  Statement s(
      impl_->db,
      "SELECT generation, best, mean, stddev, worst, diversity, inbreeding, evaluations, invalid, seconds "
      "FROM generations ORDER BY generation",
      impl_->file);
  std::vector<GenerationStats> out;
  while (s.step()) {
    GenerationStats g;
    g.generation = static_cast<int>(s.integer(0));
    g.best = s.real(1);
    g.mean = s.real(2);
    g.stddev = s.real(3);
    g.worst = s.real(4);
    g.diversity = s.real(5);
    g.inbreeding = s.real(6);
    g.evaluations = static_cast<int>(s.integer(7));
    g.invalid = static_cast<int>(s.integer(8));
    g.seconds = s.real(9);
    out.push_back(g);
  }
  return out;
}

std::vector<StoredRobot> RunStore::lineage(std::uint64_t id) const {
  std::vector<StoredRobot> out;
  std::set<std::uint64_t> seen{id};
  std::deque<std::uint64_t> queue{id};
  while (!queue.empty()) {
    const std::uint64_t next = queue.front();
    queue.pop_front();
    auto r = robot(next);
    if (!r) {
      if (out.empty()) throw Error(impl_->file.string() + ": no robot with id " + std::to_string(id));
      continue;
    }
    for (auto p : r->robot.provenance.parents)
      if (seen.insert(p).second) queue.push_back(p);
    out.push_back(std::move(*r));
  }
  return out;
}

std::vector<std::uint64_t> RunStore::children(std::uint64_t id) const {
  Statement s(impl_->db, "SELECT DISTINCT child FROM robot_parents WHERE parent = ? ORDER BY child",
              impl_->file);
  s.bind(1, id);
  std::vector<std::uint64_t> out;
  while (s.step()) out.push_back(static_cast<std::uint64_t>(s.integer(0)));
  return out;
}

std::vector<StoredRobot> RunStore::allRobots() const {
  return impl_->robotsWhere("robots r ORDER BY r.id", 0, false);
}

void RunStore::forEachRobot(const std::function<void(const StoredRobot&)>& visit) const {
  impl_->visitRobots("robots r ORDER BY r.id", 0, false, [&](StoredRobot&& r) { visit(r); });
}

std::map<int, std::vector<std::uint64_t>> RunStore::populationIds() const {
  Statement s(impl_->db, "SELECT generation, robot_id FROM populations ORDER BY generation, rank",
              impl_->file);
  std::map<int, std::vector<std::uint64_t>> out;
  while (s.step()) out[static_cast<int>(s.integer(0))].push_back(static_cast<std::uint64_t>(s.integer(1)));
  return out;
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
