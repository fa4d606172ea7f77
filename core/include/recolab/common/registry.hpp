// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file Choosing by name: the one table behind every word a user picks a piece of ReCoLab with — fitness
/// functions (fitness.cpp), rewards (reward.cpp), executors (executor.cpp), and in recolab-cli its commands
/// and benchmarks. A Registry<Entry> maps a name to an entry that carries its own properties (a fitness
/// entry knows whether it needs a goal and whether it is multi-objective, plus its one-line summary), so
/// no code elsewhere tests names ("if name == ..."), and the messages for an unknown name list the known
/// ones from the table itself.
///
/// Adding an entry, e.g. a fitness function "spiral":
///   1. write core/src/fitness/spiral_fitness.cpp (the class and a `make` function) and its test,
///      tests/core/fitness/spiral_fitness_test.cpp;
///   2. add its one entry to the list in core/src/fitness/fitness.cpp:
///        {"spiral", "circling outwards", {"spiral"}, /*needsGoal=*/false, /*multiObjective=*/false,
///         makeSpiralFitness},
///   3. nothing else: the parameter table's choices (and docs/parameters.md after regenerating it), the
///      experiment checks, the GUI's fitness list and every "known: ..." message take it from the entry.
///      tests/core/evolution/registry_test.cpp checks every entry's properties against what the code does.
/// Rewards and executors work the same way (their lists are in core/src/learning/reward.cpp and
/// core/src/evolution/executor.cpp); docs/architecture.md describes all five registries.
///
/// Why explicit lists, not self-registration, in the core: the core is a set of static libraries, and the
/// linker drops an object file nothing refers to, so a file that only registered itself from a static
/// initialiser would silently vanish; and an explicit list gives the order users see (in the parameter
/// reference, the GUI's menus and the error messages) without depending on link order. Code outside the
/// core may still add() entries at start-up (tests add rewards; an MPI build adds the "mpi" executor).
/// recolab-cli's commands and benchmarks do register themselves from their own files (one file per
/// command): those objects are linked straight into the executable, so none is dropped, the table is a
/// function-local static (built on first use, so no static-initialisation-order problem), and it is kept
/// in name order, so the order of static initialisers never shows.
///
/// Entries need a `name` member (std::string or const char*). Lookups return copies, so a table that
/// grows at run time (add()) is safe to read from any thread; add before starting parallel work so every
/// thread sees the same set.

#include <algorithm>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "recolab/common/error.hpp"

namespace recolab {

/// The order of a registry's entries (names(), entries(), the "known: ..." lists).
enum class RegistryOrder {
  Listed,  ///< as listed in the constructor; entries added later come after them, in the order added
  ByName   ///< sorted by name
};

template <typename Entry>
class Registry {
 public:
  /// `what` names the kind of entry in messages ("fitness" → "unknown fitness 'x' (known: a, b)").
  /// Throws Error if two entries share a name (a programming error, found by the registry tests).
  Registry(std::string what, std::vector<Entry> entries, RegistryOrder order = RegistryOrder::Listed)
      : what_(std::move(what)), order_(order) {
    for (auto& e : entries) {
      if (indexOf(nameOf(e))) throw Error("registry of " + what_ + ": '" + nameOf(e) + "' is listed twice");
      insert(std::move(e));
    }
  }
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// The entry called `name`, or nullopt.
  std::optional<Entry> find(std::string_view name) const {
    std::shared_lock lock(mutex_);
    if (auto i = indexOf(name)) return entries_[*i];
    return std::nullopt;
  }
  bool contains(std::string_view name) const { return find(name).has_value(); }
  /// The entry called `name`; Error unknown(name) if there is none.
  Entry get(std::string_view name) const {
    if (auto e = find(name)) return std::move(*e);
    throw Error(unknown(name));
  }
  /// Every entry, in the registry's order.
  std::vector<Entry> entries() const {
    std::shared_lock lock(mutex_);
    return entries_;
  }
  /// Every name, in the registry's order.
  std::vector<std::string> names() const {
    return names([](const Entry&) { return true; });
  }
  /// The names of the entries `keep` accepts, in the registry's order.
  template <typename Keep>
  std::vector<std::string> names(Keep keep) const {
    std::shared_lock lock(mutex_);
    std::vector<std::string> out;
    for (const auto& e : entries_)
      if (keep(e)) out.push_back(nameOf(e));
    return out;
  }
  /// The names joined by `separator`: "distance, goal, astar".
  std::string known(std::string_view separator = ", ") const { return join(names(), separator); }
  /// "unknown <what> '<name>' (known: <known()>)".
  std::string unknown(std::string_view name) const {
    return "unknown " + what_ + " '" + std::string(name) + "' (known: " + known() + ")";
  }
  /// Adds an entry, or replaces the one of the same name in its place. Returns true.
  bool add(Entry entry) {
    std::unique_lock lock(mutex_);
    if (auto i = indexOf(nameOf(entry))) {
      entries_[*i] = std::move(entry);
    } else {
      insert(std::move(entry));
    }
    return true;
  }

  /// `words` joined by `separator`.
  static std::string join(const std::vector<std::string>& words, std::string_view separator = ", ") {
    std::string s;
    for (const auto& w : words) s += (s.empty() ? "" : std::string(separator)) + w;
    return s;
  }

 private:
  static std::string nameOf(const Entry& e) { return std::string(e.name); }
  std::optional<std::size_t> indexOf(std::string_view name) const {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (nameOf(entries_[i]) == name) return i;
    return std::nullopt;
  }
  void insert(Entry e) {
    auto at = entries_.end();
    if (order_ == RegistryOrder::ByName)
      at = std::find_if(entries_.begin(), entries_.end(),
                        [&](const Entry& x) { return nameOf(e) < nameOf(x); });
    entries_.insert(at, std::move(e));
  }

  std::string what_;
  RegistryOrder order_;
  mutable std::shared_mutex mutex_;
  std::vector<Entry> entries_;
};

}  // namespace recolab
