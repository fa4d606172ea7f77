// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file JSON helpers shared by every file format: parsing with FILE:LINE:COL errors, and typed field
/// access that reports the JSON pointer of a bad field.

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "recolab/common/error.hpp"
#include "recolab/common/range.hpp"

namespace recolab {

using Json = nlohmann::json;

/// Deepest nesting of arrays and objects any input may have; deeper input is refused before it is parsed.
inline constexpr int kMaxJsonDepth = 256;

/// Parses `text`; a syntax error, a number out of double's range or nesting deeper than kMaxJsonDepth throws
/// Error "SOURCE:LINE:COL: message".
Json parseJson(std::string_view text, const std::string& source = "<string>");

/// Reads and parses a file; a missing file or a syntax error throws Error naming the file.
Json readJsonFile(const std::filesystem::path& file);

/// Writes `j` pretty-printed (2 spaces) followed by a newline; throws Error on I/O failure.
void writeJsonFile(const std::filesystem::path& file, const Json& j);

/// Reads the whole file as text; throws Error naming the file if it cannot be read.
std::string readTextFile(const std::filesystem::path& file);
/// Writes text to a file (creating parent directories); throws Error naming the file on failure.
void writeTextFile(const std::filesystem::path& file, std::string_view text);

/// Unknown keys in input files are errors unless inputs are lenient (recolab-cli --lenient): then each is a
/// warning passed to the warning handler. Process-wide; the default is strict.
void setLenientInputs(bool lenient);
bool lenientInputs();
/// Receives lenient-mode warnings (default: "warning: MESSAGE" on stderr); an empty function restores it.
void setInputWarningHandler(std::function<void(const std::string&)> handler);

/// What a JSON document is, judged by its shape: "robot", "RoboGen robot", "arena", "experiment",
/// "simulation settings", or "" when it looks like none of them.
std::string jsonFileKind(const Json& j);
/// Fails with "SOURCE is a KIND file, not WANTED" when `j` is recognisably another kind of file than
/// `wanted` (one of jsonFileKind's names).
void requireFileKind(const Json& j, const std::string& source, const std::string& wanted);

class JsonKeyLog;

/// A position inside a JSON document being decoded: which source it came from and the JSON pointer of the
/// current value. Decoders pass it down so every error names the exact field.
class JsonCursor {
 public:
  JsonCursor(const Json& value, std::string source, std::string path = "")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  /// A cursor at the root of a whole document that records which keys the decoder asks for (has, [],
  /// optional, get*), so checkUnknownKeys() can report every other key.
  static JsonCursor document(const Json& root, std::string source);
  /// For a document() cursor: every key of an object the decoder looked into but never asked for is an
  /// error "unknown key 'muu' (did you mean 'mu'?)" at its JSON pointer, or with lenient inputs a warning.
  void checkUnknownKeys() const;
  /// Marks every key of this object as known (objects whose keys are free-form).
  void acceptAllKeys() const;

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

  bool has(std::string_view key) const;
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
  /// The optional number `key` (else `fallback`), refused with the range's reason when outside `range` (with
  /// `unit` after the range: "must be in (0, 3600] s, got 4000").
  double getDoubleIn(std::string_view key, double fallback, const ValueRange& range,
                     std::string_view unit = {}) const;
  long long getIntIn(std::string_view key, long long fallback, const ValueRange& range) const;
  long long getIntIn(std::string_view key, long long fallback, long long lo, long long hi) const;
  /// An optional integer field stored in an `int`: a value outside int's range is an error naming the field
  /// (cast, it would wrap: 4294967297 would become 1).
  int getIntField(std::string_view key, int fallback) const;

 private:
  JsonCursor child(const Json& value, const std::string& key) const;
  const Json* value_;
  std::string source_;
  std::string path_;
  std::shared_ptr<JsonKeyLog> log_;  // set on document() cursors and their children
};

/// Decodes a whole document: `decode(cursor)` at its root, then checkUnknownKeys().
template <class Decode>
auto decodeDocument(const Json& root, const std::string& source, Decode&& decode) {
  const JsonCursor c = JsonCursor::document(root, source);
  auto result = decode(c);
  c.checkUnknownKeys();
  return result;
}

}  // namespace recolab
