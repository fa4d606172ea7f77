// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli tables: a whole run as CSV tables (generations, robots, lineage edges, populations and the
// learning episodes), for pandas, R or a spreadsheet.

#include <filesystem>
#include <iostream>
#include <map>

#include "cli.hpp"
#include "recolab/body/body.hpp"
#include "recolab/evolution/run_store.hpp"
#include "run_output.hpp"

namespace recolab::cli {
namespace {

namespace fs = std::filesystem;

const char* kTablesUsage =
    "usage: recolab-cli tables RUN.db -o DIR [--force]\n"
    "\n"
    "Writes the whole run as CSV tables into DIR (created if needed), each with a header row: RFC 4180\n"
    "quoting, '.' decimals, every double printed round-trip exact, 1/0 for yes/no, the column names of the\n"
    "JSON outputs (stats --json, best --json, lineage --json, learn --json). docs/analysis.md describes\n"
    "every column.\n"
    "\n"
    "  generations.csv  one row per generation, the columns of stats --csv\n"
    "  robots.csv       one row per robot ever evaluated: id, born, parents and operators "
    "(space-separated),\n"
    "                   origin, fitness, reachedGoal, reachTime, valid, invalidReason, parts, motors,\n"
    "                   sensors, the learning columns, seconds, and one column terms.NAME per fitness term\n"
    "  lineage.csv      one row per parent -> child edge: parent, child, position (0 the parent mutated,\n"
    "                   1 the crossover partner)\n"
    "  populations.csv  the ranked population of every generation: generation, rank (0 = best), id\n"
    "  episodes.csv     with lifetime learning: id, episode (1, 2, ...), reward of every robot that learned\n"
    "\n"
    "  -o, --output DIR  the directory to write\n"
    "  --force           overwrite tables DIR already holds (otherwise they are an error)\n";

constexpr const char* kTables[] = {"generations.csv", "robots.csv", "lineage.csv", "populations.csv",
                                   "episodes.csv"};

std::string yesNo(bool b) {
  return b ? "1" : "0";
}

template <typename List, typename Format>
std::string spaced(const List& list, Format format) {
  std::string s;
  for (const auto& x : list) s += (s.empty() ? "" : " ") + format(x);
  return s;
}

std::string optionalDouble(const std::optional<double>& v) {
  return v ? exactDouble(*v) : std::string();
}

int runTables(Args& args) {
  const auto output = args.option("--output", "-o");
  const bool force = args.flag("--force");
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1) throw UsageError("expected one run database");
  if (!output) throw UsageError("-o DIR is required");

  const evolution::RunStore store = evolution::RunStore::open(pos[0], true);
  const fs::path dir = *output;
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw Error(dir.string() + ": exists and is not a directory");
  for (const char* name : kTables) {
    if (!fs::exists(dir / name)) continue;
    if (!force) throw Error((dir / name).string() + ": already exists; use --force to overwrite it");
    fs::remove(dir / name);  // also a stale episodes.csv the run would not write again
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create the directory: " + ec.message());

  std::vector<std::pair<std::string, long long>> written;
  const auto finish = [&](CsvWriter& w, const char* name) { written.emplace_back(name, w.close()); };

  {
    CsvWriter generations((dir / "generations.csv").string());
    writeGenerationsCsv(generations, store.stats());
    finish(generations, "generations.csv");
  }
  {
    CsvWriter populations((dir / "populations.csv").string());
    populations.row({"generation", "rank", "id"});
    for (const auto& [generation, ids] : store.populationIds())
      for (std::size_t rank = 0; rank < ids.size(); ++rank)
        populations.row({std::to_string(generation), std::to_string(rank), std::to_string(ids[rank])});
    finish(populations, "populations.csv");
  }

  // Robots stream by in id order; their rows wait for the term columns, known only after the last robot.
  struct Row {
    std::vector<std::string> fields;
    std::vector<std::pair<std::string, double>> terms;
  };
  std::vector<Row> rows;
  std::vector<std::string> termNames;
  std::map<std::string, std::size_t> termColumn;
  CsvWriter lineage((dir / "lineage.csv").string());
  lineage.row({"parent", "child", "position"});
  const bool learned = store.experiment().learning.enabled;
  std::optional<CsvWriter> episodes;
  if (learned) {
    episodes.emplace((dir / "episodes.csv").string());
    episodes->row({"id", "episode", "reward"});
  }
  store.forEachRobot([&](const evolution::StoredRobot& r) {
    const auto& p = r.robot.provenance;
    const auto& res = r.result;
    const auto body = body::stats(r.robot.body);
    const auto& l = res.learning;
    Row row;
    row.fields = {std::to_string(p.id),
                  std::to_string(p.generation),
                  spaced(p.parents, [](std::uint64_t q) { return std::to_string(q); }),
                  spaced(p.operators, [](const std::string& o) { return o; }),
                  p.origin,
                  exactDouble(res.score.fitness),
                  yesNo(res.score.reachedGoal),
                  exactDouble(res.score.reachTime),
                  yesNo(res.valid),
                  res.invalidReason,
                  std::to_string(body.parts),
                  std::to_string(body.motors),
                  std::to_string(body.sensors),
                  optionalDouble(res.fitnessBeforeLearning),
                  yesNo(l.has_value()),
                  l ? yesNo(l->skipped) : "",
                  l ? l->skipReason : "",
                  l ? yesNo(l->valid) : "",
                  l ? l->invalidReason : "",
                  l ? std::to_string(l->episodeRewards.size()) : "",
                  exactDouble(res.seconds)};
    row.terms = res.score.terms;
    for (const auto& [name, value] : row.terms)
      if (termColumn.emplace(name, termNames.size()).second) termNames.push_back(name);
    rows.push_back(std::move(row));
    for (std::size_t k = 0; k < p.parents.size(); ++k)
      lineage.row({std::to_string(p.parents[k]), std::to_string(p.id), std::to_string(k)});
    if (episodes && l)
      for (std::size_t e = 0; e < l->episodeRewards.size(); ++e)
        episodes->row({std::to_string(p.id), std::to_string(e + 1),
                       exactDouble(static_cast<double>(l->episodeRewards[e]))});
  });
  finish(lineage, "lineage.csv");
  if (episodes) finish(*episodes, "episodes.csv");

  CsvWriter robots((dir / "robots.csv").string());
  std::vector<std::string> header{"id",
                                  "born",
                                  "parents",
                                  "operators",
                                  "origin",
                                  "fitness",
                                  "reachedGoal",
                                  "reachTime",
                                  "valid",
                                  "invalidReason",
                                  "parts",
                                  "motors",
                                  "sensors",
                                  "fitnessBeforeLearning",
                                  "learning",
                                  "learningSkipped",
                                  "skipReason",
                                  "learningValid",
                                  "learningInvalidReason",
                                  "episodes",
                                  "seconds"};
  for (const auto& name : termNames) header.push_back("terms." + name);
  robots.row(header);
  for (auto& row : rows) {
    row.fields.resize(row.fields.size() + termNames.size());
    const std::size_t first = row.fields.size() - termNames.size();
    for (const auto& [name, value] : row.terms) row.fields[first + termColumn.at(name)] = exactDouble(value);
    robots.row(row.fields);
  }
  finish(robots, "robots.csv");

  for (const auto& [name, count] : written)
    std::cout << "wrote " << (dir / name).string() << ": " << count << " row(s)\n";
  return 0;
}

const bool kTablesRegistered =
    registerCommand({"tables", "a whole run as CSV tables (generations, robots, lineage, learning)",
                     kTablesUsage, runTables});

}  // namespace
}  // namespace recolab::cli
