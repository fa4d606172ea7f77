// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RunStore::Impl: what a RunStore holds (recolab/evolution/run_store.hpp), and what its files share: the
// format's constants, SQLite statements, the genome cache. Its member functions are defined by concept:
// - run_store.cpp: the database file: its schema, creating and opening it (with its checks), the one-writer
//   lock, closing it, and the meta table (the experiment as stored, the physics revision and its notices);
// - run_store_genomes.cpp: the genomes as stored: zlib compression against the first parent's genome, the
//   chains read back, the cache of decoded texts;
// - run_store_robots.cpp: the robots and generations: committing a generation, reading robots back, the
//   queries (populations, statistics, lineage).
// Internal to the evolution library.

#include <sqlite3.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "recolab/common/error.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::evolution::detail {

inline constexpr const char* kRunFormat = "recolab-run";
// Schema version 2 stores each genome compressed (zlib), against its first parent's genome where it can;
// version 1 (every run written before 23 December 2026) stores it as JSON text. This build writes version 2
// and reads both; a resumed version-1 run stays version 1 (text genomes), so the build that wrote it can
// still read it. Builds before version 2 refuse a version-2 file with "schema version 2 is not supported".
inline constexpr int kSchemaVersion = 2;
inline constexpr int kTextGenomeSchemaVersion = 1;
// A genome is stored against its first parent's only while that parent's chain of such genomes is shorter
// than this; otherwise it is a keyframe (compressed alone). Reading a genome decompresses at most this many.
inline constexpr int kKeyframeInterval = 16;
// Decoded genome texts kept for reading chains and for the next generation's parents (about 2,000 genomes
// of the default preset's size).
inline constexpr std::size_t kGenomeCacheBytes = std::size_t{8} << 20;
// A genome that decompresses to more than this is taken to be damaged.
inline constexpr std::size_t kMaxGenomeBytes = std::size_t{1} << 30;
// SQLite's application id (header bytes 68-71, big-endian): "RCoL". It lets file managers recognise a run
// database by its content (the application/x-recolab-run MIME type); runs written before 0.2.0 have 0.
inline constexpr int kApplicationId = 0x52436F4C;
inline constexpr int kBusyTimeoutMs = 10000;  // a viewer and the evolver may touch the file at the same time

inline constexpr const char* kRobotColumns =
    "r.id, r.genome, r.fitness, r.terms, r.reached_goal, r.reach_time, r.valid, r.reason, r.fitness_before, "
    "r.learning, r.learning_skipped, r.learning_skip_reason, r.learning_valid, r.learning_reason, "
    "r.episode_rewards, r.motors, r.first_motors, r.last_motors, r.learned_brain, r.seconds";
// The columns that decode a stored genome, after kRobotColumns (version 1 has neither: text genomes).
inline constexpr const char* kGenomeBaseColumns = ", r.genome_base, r.genome_depth";
inline constexpr const char* kNoGenomeBaseColumns = ", NULL, 0";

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

// The one writer of a run database (run_store.cpp).
class WriterLock;

// Control characters (e.g. the NUL bytes of a damaged row) made visible in a message.
inline std::string printable(const std::string& text) {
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

// A genome compressed by zlib, and back (run_store_genomes.cpp).
std::string deflateGenome(const std::string& text, const std::string* dictionary);
std::string inflateGenome(const std::string& blob, const std::string* dictionary);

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

}  // namespace recolab::evolution::detail

namespace recolab::evolution {

struct RunStore::Impl {
  using Statement = detail::Statement;
  using GenomeCache = detail::GenomeCache;
  using StoredGenome = detail::StoredGenome;

  sqlite3* db = nullptr;
  std::filesystem::path file;
  bool readOnly = false;
  /// Computed before the RoboGen build (physics revision 3 or earlier): its bodies are Recolab3 bodies.
  bool recolab3Bodies = false;
  /// Held by a store opened for writing, from before the file is touched until after it is closed.
  std::unique_ptr<detail::WriterLock> lock;
  /// Set once a store opened for writing has put the file in WAL mode (a file refused on opening, e.g. a
  /// damaged one, is closed untouched).
  bool inWal = false;
  /// meta "schema_version": 1 stores genomes as JSON text (and is kept so when resumed), 2 compressed.
  int schemaVersion = detail::kSchemaVersion;
  /// Decoded genomes: the chains read recently, and the last committed robots (the next parents).
  mutable GenomeCache genomeCache;
  mutable std::mutex genomeMutex;  ///< guards genomeCache (a store may be read from several threads)

  ~Impl();  // run_store.cpp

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
    sqlite3_busy_timeout(db, detail::kBusyTimeoutMs);
  }
  void openDb(int flags) { openDb(flags, file.string()); }
  void closeDb() {
    sqlite3_close_v2(db);
    db = nullptr;
  }

  bool compressesGenomes() const { return schemaVersion != detail::kTextGenomeSchemaVersion; }
  std::string genomeColumns() const {
    return compressesGenomes() ? detail::kGenomeBaseColumns : detail::kNoGenomeBaseColumns;
  }

  // ---- run_store_genomes.cpp ----
  static StoredGenome storedGenome(const Statement& s, int c0, int baseColumn);
  std::optional<StoredGenome> loadGenome(std::uint64_t id) const;
  std::string genomeText(const StoredGenome& g) const;
  std::optional<GenomeCache::Entry> genomeEntry(
      std::uint64_t id, const std::map<std::uint64_t, GenomeCache::Entry>& batch) const;

  // ---- run_store_robots.cpp ----
  StoredRobot readRobot(const Statement& s, int c0, int baseColumn) const;
  void visitRobots(const std::string& clause, std::int64_t arg, bool bindArg,
                   const std::function<void(StoredRobot&&)>& visit) const;
  std::vector<StoredRobot> robotsWhere(const std::string& clause, std::int64_t arg, bool bindArg) const;
};

}  // namespace recolab::evolution
