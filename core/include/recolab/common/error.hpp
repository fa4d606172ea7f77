// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Errors reported to the user: every bad input names where it came from and why it is wrong.

#include <stdexcept>
#include <string>

namespace recolab {

/// A user-facing error about an input (file, field, parameter). what() is the full message, e.g.
/// "robot.json:12:5: unexpected end of input" or "exp.json: /ea/mu: must be at least 1, got 0".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An error about one field of a structured input. `source` is a file name (or "<string>"), `path` a JSON
/// pointer to the field ("/body/parts/3/type"), `reason` what is wrong.
class FieldError : public Error {
 public:
  FieldError(std::string source, std::string path, std::string reason)
      : Error(format(source, path, reason)),
        source_(std::move(source)),
        path_(std::move(path)),
        reason_(std::move(reason)) {}

  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& source, const std::string& path, const std::string& reason) {
    std::string s = source.empty() ? std::string("<input>") : source;
    if (!path.empty()) s += ": " + path;
    return s + ": " + reason;
  }
  std::string source_, path_, reason_;
};

}  // namespace recolab
