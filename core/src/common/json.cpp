// SPDX-License-Identifier: GPL-3.0-or-later
#include "recolab/common/json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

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

Json parseJson(std::string_view text, const std::string& source) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // nlohmann's byte index points one past the offending character.
    const std::size_t pos = e.byte > 0 ? e.byte - 1 : 0;
    auto [line, col] = lineColumn(text, pos);
    std::string what = e.what();
    // Strip nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
    if (auto k = what.find(": "); k != std::string::npos && what.rfind("[json.exception", 0) == 0) {
      what = what.substr(k + 2);
    }
    throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + what);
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

const JsonCursor& JsonCursor::requireObject() const {
  if (!value_->is_object()) fail("expected an object, got " + typeName(*value_));
  return *this;
}

const JsonCursor& JsonCursor::requireArray() const {
  if (!value_->is_array()) fail("expected an array, got " + typeName(*value_));
  return *this;
}

JsonCursor JsonCursor::operator[](std::string_view key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end()) fail("missing field '" + std::string(key) + "'");
  return JsonCursor(*it, source_, path_ + "/" + std::string(key));
}

std::optional<JsonCursor> JsonCursor::optional(std::string_view key) const {
  requireObject();
  auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonCursor(*it, source_, path_ + "/" + std::string(key));
}

JsonCursor JsonCursor::at(std::size_t i) const {
  requireArray();
  if (i >= value_->size()) fail("index " + std::to_string(i) + " out of range");
  return JsonCursor((*value_)[i], source_, path_ + "/" + std::to_string(i));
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

namespace {
std::string num(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}
}  // namespace

double JsonCursor::getDoubleIn(std::string_view key, double fallback, double lo, double hi) const {
  auto c = optional(key);
  if (!c) return fallback;
  const double v = c->getDouble();
  if (v < lo || v > hi) c->fail("must be in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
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
  auto c = optional(key);
  if (!c) return fallback;
  const long long v = c->getInt();
  if (v < lo || v > hi)
    c->fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

}  // namespace recolab
