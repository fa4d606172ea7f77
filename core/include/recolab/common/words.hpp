// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The words that name an enumeration's values in files and on the command line, in one table per
// enumeration: its writing (wordOf), its reading, former words included (fromWord), the list a choice offers
// (currentWords) and the "\"a\", \"b\" or \"c\"" an error message names (wordList) all come from that table.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace recolab {

/// One value's word. A former word (a name a value had in an earlier release) is still read, never written
/// nor offered; a value's current word comes first in its table.
template <typename E>
struct EnumWord {
  E value;
  std::string_view word;
  bool former = false;
};

/// The current word of `v` (the first non-former entry of `table` for it; empty if it has none).
template <typename E, std::size_t N>
constexpr std::string_view wordOf(const EnumWord<E> (&table)[N], E v) {
  for (const EnumWord<E>& w : table)
    if (w.value == v && !w.former) return w.word;
  return {};
}

/// The value `word` names, current or former; nullopt for any other word.
template <typename E, std::size_t N>
constexpr std::optional<E> fromWord(const EnumWord<E> (&table)[N], std::string_view word) {
  for (const EnumWord<E>& w : table)
    if (w.word == word) return w.value;
  return std::nullopt;
}

/// The current words, in table order: what a choice offers.
template <typename E, std::size_t N>
std::vector<std::string> currentWords(const EnumWord<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const EnumWord<E>& w : table)
    if (!w.former) out.emplace_back(w.word);
  return out;
}

/// The current words quoted and joined as a message names them: "a", "b" or "c".
template <typename E, std::size_t N>
std::string wordList(const EnumWord<E> (&table)[N]) {
  const std::vector<std::string> words = currentWords(table);
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i)
    out += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + ("\"" + words[i] + "\"");
  return out;
}

}  // namespace recolab
