// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Between Qt's file names and the core's std::filesystem paths, through UTF-16 so that no character is lost
// whatever the locale's narrow encoding.

#include <QString>
#include <filesystem>

namespace recolab::widgets {

inline std::filesystem::path toPath(const QString& file) {
  return std::filesystem::path(file.toStdU16String());
}

inline QString fromPath(const std::filesystem::path& p) {
  return QString::fromStdU16String(p.u16string());
}

}  // namespace recolab::widgets
