// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file JSON helpers shared by every file format: parsing with FILE:LINE:COL errors, and typed field
/// access that reports the JSON pointer of a bad field.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "recolab/common/error.hpp"

namespace recolab {

using Json = nlohmann::json;

/// Parses `text`; a syntax error throws Error "SOURCE:LINE:COL: message".
Json parseJson(std::string_view text, const std::string& source = "<string>");

/// Reads and parses a file; a missing file or a syntax error throws Error naming the file.
Json readJsonFile(const std::filesystem::path& file);

/// Writes `j` pretty-printed (2 spaces) followed by a newline; throws Error on I/O failure.
void writeJsonFile(const std::filesystem::path& file, const Json& j);

/// Reads the whole file as text; throws Error naming the file if it cannot be read.
std::string readTextFile(const std::filesystem::path& file);
/// Writes text to a file (creating parent directories); throws Error naming the file on failure.
void writeTextFile(const std::filesystem::path& file, std::string_view text);

/// A position inside a JSON document being decoded: which source it came from and the JSON pointer of the
/// current value. Decoders pass it down so every error names the exact field.
class JsonCursor {
 public:
  JsonCursor(const Json& value, std::string source, std::string path = "")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const Json& value() const { return *value_; }
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }

  /// Throws FieldError at this position.
  [[noreturn]] void fail(const std::string& reason) const {
    throw FieldError(source_, path_.empty() ? "/" : path_, reason);
  }

  /// Requires this value to be an object / array (else fails with "expected an object").
  const JsonCursor& requireObject() const;
  const JsonCursor& requireArray() const;

  bool has(std::string_view key) const { return value_->is_object() && value_->contains(key); }
  /// The child `key`; fails with "missing field 'key'" if absent.
  JsonCursor operator[](std::string_view key) const;
  /// The child `key` if present.
  std::optional<JsonCursor> optional(std::string_view key) const;
  /// Array element i.
  JsonCursor at(std::size_t i) const;
  std::size_t size() const { return value_->size(); }

  double getDouble() const;
  long long getInt() const;
  bool getBool() const;
  std::string getString() const;

  /// Field access with a default when the key is absent (a present field of the wrong type still fails).
  double getDouble(std::string_view key, double fallback) const;
  long long getInt(std::string_view key, long long fallback) const;
  bool getBool(std::string_view key, bool fallback) const;
  std::string getString(std::string_view key, const std::string& fallback) const;

  /// Numeric range checks that fail with "must be in [lo, hi], got v".
  double getDoubleIn(std::string_view key, double fallback, double lo, double hi) const;
  long long getIntIn(std::string_view key, long long fallback, long long lo, long long hi) const;
  /// An optional integer field stored in an `int`: a value outside int's range is an error naming the field
  /// (cast, it would wrap: 4294967297 would become 1).
  int getIntField(std::string_view key, int fallback) const;

 private:
  const Json* value_;
  std::string source_;
  std::string path_;
};

}  // namespace recolab
