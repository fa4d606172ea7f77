// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/common/json.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "recolab/common/range.hpp"
#include "recolab/common/text.hpp"

namespace recolab {

namespace {

// Line and column (1-based) of byte offset `pos` in `text`.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t pos) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

std::string typeName(const Json& j) {
  return j.type_name();
}

}  // namespace

namespace {

// Refuses nesting deeper than kMaxJsonDepth before nlohmann builds (and later destroys, recursively) the
// document: 100,000 nested arrays would overflow the stack. Strings are skipped, so brackets inside them
// do not count.
void checkDepth(std::string_view text, const std::string& source) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (inString) {
      if (ch == '\\')
        ++i;
      else if (ch == '"')
        inString = false;
      continue;
    }
    if (ch == '"') {
      inString = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > kMaxJsonDepth) {
        auto [line, col] = lineColumn(text, i);
        throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                    ": nesting deeper than " + std::to_string(kMaxJsonDepth) +
                    " levels of arrays and objects");
      }
    } else if (ch == ']' || ch == '}') {
      if (depth > 0) --depth;
    }
  }
}

// A SAX handler that only remembers where the parser stopped: used to place errors (a number too large
// for a double) that nlohmann's DOM parser reports without a position.
struct ErrorLocator : nlohmann::json_sax<Json> {
  std::size_t position = 0;
  bool failed = false;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t pos, const std::string&, const nlohmann::detail::exception&) override {
    position = pos;
    failed = true;
    return false;
  }
};

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
std::string stripPrefix(std::string what) {
  if (what.rfind("[json.exception", 0) == 0) {
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    if (what.rfind("parse error", 0) == 0) {
      if (auto k = what.find(": "); k != std::string::npos) what = what.substr(k + 2);
    }
  }
  return what;
}

}  // namespace

Json parseJson(std::string_view text, const std::string& source) {
  checkDepth(text, source);
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // nlohmann's byte index points one past the offending character.
    const std::size_t pos = e.byte > 0 ? e.byte - 1 : 0;
    auto [line, col] = lineColumn(text, pos);
    throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                stripPrefix(e.what()));
  } catch (const Json::exception& e) {
    // E.g. "number overflow parsing '1e309'" (out_of_range.406): find where the parser stopped.
    ErrorLocator locator;
    (void)Json::sax_parse(text.begin(), text.end(), &locator);
    const std::size_t pos = locator.position > 0 ? locator.position - 1 : 0;
    auto [line, col] = lineColumn(text, pos);
    throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                stripPrefix(e.what()));
  }
}

std::string readTextFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(file.string() + ": read error");
  return ss.str();
}

Json readJsonFile(const std::filesystem::path& file) {
  return parseJson(readTextFile(file), file.string());
}

void writeTextFile(const std::filesystem::path& file, std::string_view text) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(file.string() + ": cannot open file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw Error(file.string() + ": write error");
}

void writeJsonFile(const std::filesystem::path& file, const Json& j) {
  writeTextFile(file, j.dump(2) + "\n");
}

// Which keys of which objects (by address inside one document) a decoder asked for.
class JsonKeyLog {
 public:
  void visit(const Json* object) { asked_[object]; }
  void note(const Json* object, std::string_view key) { asked_[object].emplace(key); }
  void acceptAll(const Json* object) { all_.insert(object); }

  struct Unknown {
    std::string path, key;
    std::vector<std::string> known;
  };
  // Unknown keys below `j` (pointer `path`), depth first in key order.
  void collect(const Json& j, const std::string& path, std::vector<Unknown>& out) const {
    if (j.is_object()) {
      auto it = asked_.find(&j);
      const bool checked = it != asked_.end() && all_.count(&j) == 0;
      for (auto e = j.begin(); e != j.end(); ++e) {
        const std::string childPath = path + "/" + escapePointer(e.key());
        if (checked && it->second.count(e.key()) == 0) {
          out.push_back({childPath, e.key(), {it->second.begin(), it->second.end()}});
          continue;  // nothing below an unknown key was read
        }
        collect(e.value(), childPath, out);
      }
    } else if (j.is_array()) {
      for (std::size_t i = 0; i < j.size(); ++i) collect(j[i], path + "/" + std::to_string(i), out);
    }
  }

 private:
  static std::string escapePointer(const std::string& key) {  // RFC 6901: '~' -> "~0", '/' -> "~1"
    std::string r;
    for (char ch : key) {
      if (ch == '~')
        r += "~0";
      else if (ch == '/')
        r += "~1";
      else
        r += ch;
    }
    return r;
  }
  std::unordered_map<const Json*, std::set<std::string, std::less<>>> asked_;
  std::set<const Json*> all_;
};

namespace {

std::atomic<bool> gLenient{false};
std::mutex gWarnMutex;
std::function<void(const std::string&)> gWarn;

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// "(did you mean 'mu'?)" for the nearest known key, or the list of known keys when none is near.
std::string suggestion(const std::string& key, const std::vector<std::string>& known) {
  if (known.empty()) return "(this object takes no keys)";
  std::size_t best = std::numeric_limits<std::size_t>::max();
  const std::string* nearest = nullptr;
  for (const auto& k : known) {
    const std::size_t d = editDistance(key, k);
    if (d < best) best = d, nearest = &k;
  }
  if (best < key.size() && best <= std::max<std::size_t>(2, key.size() / 3))
    return "(did you mean '" + *nearest + "'?)";
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return "(known keys here: " + list + ")";
}

}  // namespace

void setLenientInputs(bool lenient) {
  gLenient = lenient;
}
bool lenientInputs() {
  return gLenient;
}
void setInputWarningHandler(std::function<void(const std::string&)> handler) {
  std::lock_guard lock(gWarnMutex);
  gWarn = std::move(handler);
}

JsonCursor JsonCursor::document(const Json& root, std::string source) {
  JsonCursor c(root, std::move(source));
  c.log_ = std::make_shared<JsonKeyLog>();
  return c;
}

void JsonCursor::acceptAllKeys() const {
  if (log_ && value_->is_object()) log_->acceptAll(value_);
}

void JsonCursor::checkUnknownKeys() const {
  if (!log_) return;
  std::vector<JsonKeyLog::Unknown> unknown;
  log_->collect(*value_, path_, unknown);
  for (const auto& u : unknown) {
    const std::string reason = "unknown key '" + u.key + "' " + suggestion(u.key, u.known);
    if (!gLenient) throw FieldError(source_, u.path, reason);
    const std::string message = FieldError(source_, u.path, reason + "; ignored").what();
    std::lock_guard lock(gWarnMutex);
    if (gWarn)
      gWarn(message);
    else
      std::cerr << "warning: " << message << "\n";
  }
}

namespace {
bool hasAny(const Json& j, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (j.contains(k)) return true;
  return false;
}
std::string withArticle(const std::string& kind) {
  const char c = kind.empty() ? 'x' : kind[0];
  return (c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' ? "an " : "a ") + kind;
}
}  // namespace

std::string jsonFileKind(const Json& j) {
  if (!j.is_object()) return "";
  if (auto f = j.find("format"); f != j.end() && f->is_string()) {
    const std::string format = f->get<std::string>();
    if (format == "recolab-robot") return "robot";
    if (format == "recolab-experiment") return "experiment";
    if (format == "recolab-arena") return "arena";
  }
  if (auto b = j.find("body"); b != j.end() && b->is_object() && b->contains("part")) return "RoboGen robot";
  if (hasAny(j, {"ea", "fitness", "learning", "seedRobots", "sim", "arenaFile", "arena", "goal"}))
    return "experiment";
  if (auto b = j.find("body"); b != j.end() && b->is_object() && b->contains("type")) return "robot";
  if (hasAny(j, {"size", "wall", "floor", "obstacles", "goals", "start", "starts", "lights"})) return "arena";
  if (hasAny(j, {"timeStep",
                 "seconds",
                 "actuationHz",
                 "engine",
                 "gravity",
                 "solverIterations",
                 "jointIterations",
                 "jointSolver",
                 "contactPoints",
                 "bulletContacts",
                 "bulletSolver",
                 "acosTurnRate",
                 "selfCollision",
                 "holdSteps",
                 "startHeight",
                 "maxLinearVelocity",
                 "maxAngularVelocity",
                 "maxSeparation",
                 "servo",
                 "noise"}))
    return "simulation settings";
  return "";
}

void requireFileKind(const Json& j, const std::string& source, const std::string& wanted) {
  const std::string kind = jsonFileKind(j);
  if (kind.empty() || kind == wanted) return;
  if (wanted == "robot" && kind == "RoboGen robot") return;
  throw Error(source + " is " + withArticle(kind) + " file, not " + withArticle(wanted));
}

const JsonCursor& JsonCursor::requireObject() const {
  if (!value_->is_object()) fail("expected an object, got " + typeName(*value_));
  if (log_) log_->visit(value_);
  return *this;
}

bool JsonCursor::has(std::string_view key) const {
  if (!value_->is_object()) return false;
  if (log_) log_->note(value_, key);
  return value_->contains(key);
}

const JsonCursor& JsonCursor::requireArray() const {
  if (!value_->is_array()) fail("expected an array, got " + typeName(*value_));
  return *this;
}

JsonCursor JsonCursor::child(const Json& value, const std::string& key) const {
  JsonCursor c(value, source_, path_ + "/" + key);
  c.log_ = log_;
  return c;
}

JsonCursor JsonCursor::operator[](std::string_view key) const {
  requireObject();
  if (log_) log_->note(value_, key);
  auto it = value_->find(key);
  if (it == value_->end()) fail("missing field '" + std::string(key) + "'");
  return child(*it, std::string(key));
}

std::optional<JsonCursor> JsonCursor::optional(std::string_view key) const {
  requireObject();
  if (log_) log_->note(value_, key);
  auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return child(*it, std::string(key));
}

JsonCursor JsonCursor::at(std::size_t i) const {
  requireArray();
  if (i >= value_->size()) fail("index " + std::to_string(i) + " out of range");
  return child((*value_)[i], std::to_string(i));
}

double JsonCursor::getDouble() const {
  if (!value_->is_number()) fail("expected a number, got " + typeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

long long JsonCursor::getInt() const {
  if (value_->is_number_integer()) return value_->get<long long>();
  if (value_->is_number_float()) {
    const double d = value_->get<double>();
    if (d == static_cast<double>(static_cast<long long>(d))) return static_cast<long long>(d);
  }
  fail("expected an integer, got " + (value_->is_number() ? value_->dump() : typeName(*value_)));
}

bool JsonCursor::getBool() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + typeName(*value_));
  return value_->get<bool>();
}

std::string JsonCursor::getString() const {
  if (!value_->is_string()) fail("expected a string, got " + typeName(*value_));
  return value_->get<std::string>();
}

double JsonCursor::getDouble(std::string_view key, double fallback) const {
  auto c = optional(key);
  return c ? c->getDouble() : fallback;
}
long long JsonCursor::getInt(std::string_view key, long long fallback) const {
  auto c = optional(key);
  return c ? c->getInt() : fallback;
}
bool JsonCursor::getBool(std::string_view key, bool fallback) const {
  auto c = optional(key);
  return c ? c->getBool() : fallback;
}
std::string JsonCursor::getString(std::string_view key, const std::string& fallback) const {
  auto c = optional(key);
  return c ? c->getString() : fallback;
}

double JsonCursor::getDoubleIn(std::string_view key, double fallback, double lo, double hi) const {
  return getDoubleIn(key, fallback, ValueRange{lo, hi});
}

double JsonCursor::getDoubleIn(std::string_view key, double fallback, const ValueRange& range,
                               std::string_view unit) const {
  auto c = optional(key);
  if (!c) return fallback;
  const double v = c->getDouble();
  if (const std::string why = range.problem(v, false, unit); !why.empty()) c->fail(why);
  return v;
}

long long JsonCursor::getIntIn(std::string_view key, long long fallback, const ValueRange& range) const {
  auto c = optional(key);
  if (!c) return fallback;
  const long long v = c->getInt();
  if (const std::string why = range.problem(static_cast<double>(v), true); !why.empty()) c->fail(why);
  return v;
}

int JsonCursor::getIntField(std::string_view key, int fallback) const {
  auto c = optional(key);
  if (!c) return fallback;
  const long long v = c->getInt();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    c->fail("is out of range: " + std::to_string(v) + " (at most " +
            std::to_string(std::numeric_limits<int>::max()) + ")");
  return static_cast<int>(v);
}

long long JsonCursor::getIntIn(std::string_view key, long long fallback, long long lo, long long hi) const {
  return getIntIn(key, fallback, ValueRange{static_cast<double>(lo), static_cast<double>(hi)});
}

}  // namespace recolab
