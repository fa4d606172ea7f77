// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli lineage: the ancestors of one robot of a run, with their fitness and the operators that made
// them.

#include <cstdio>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "recolab/evolution/run_store.hpp"

namespace recolab::cli {
namespace {

const char* kLineageUsage =
    "usage: recolab-cli lineage RUN.db ROBOT_ID [--json | --dot]\n"
    "\n"
    "Lists ROBOT_ID and all its ancestors (breadth-first, each once) with birth generation, parents,\n"
    "variation operators, fitness and validity. 'recolab-cli best RUN.db' gives the id of the best robot.\n"
    "\n"
    "  --json   one JSON array of ancestors (birth generation as \"born\", as `best --json` names it; also\n"
    "           as \"generation\", the name of ReCoLab 0.2.0)\n"
    "  --dot    the lineage as a Graphviz graph (parents above their children, an edge per parent labelled\n"
    "           with the child's operators; invalid robots dashed): recolab-cli lineage RUN.db ID --dot |\n"
    "           dot -Tsvg > lineage.svg\n";

int runLineage(Args& args) {
  const bool json = args.flag("--json");
  const bool dot = args.flag("--dot");
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 2) throw UsageError("expected RUN.db and ROBOT_ID");
  if (json && dot) throw UsageError("--json and --dot: choose one");
  std::uint64_t id = 0;
  try {
    std::size_t n = 0;
    id = std::stoull(pos[1], &n);
    if (n != pos[1].size() || pos[1][0] == '-') throw std::invalid_argument("id");
  } catch (const std::exception&) {
    throw UsageError("ROBOT_ID: expected a positive integer, got '" + pos[1] + "'");
  }
  const evolution::RunStore store = evolution::RunStore::open(pos[0], true);
  if (!store.robot(id)) throw Error(pos[0] + ": no robot with id " + pos[1]);
  const auto line = store.lineage(id);
  if (json) {
    Json a = Json::array();
    for (const auto& r : line) {
      const auto& p = r.robot.provenance;
      a.push_back({{"id", p.id},
                   {"born", p.generation},
                   {"generation", p.generation},
                   {"parents", p.parents},
                   {"operators", p.operators},
                   {"origin", p.origin},
                   {"fitness", r.result.score.fitness},
                   {"valid", r.result.valid}});
    }
    std::cout << a.dump() << "\n";
    return 0;
  }
  if (dot) {
    std::printf("digraph lineage {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n");
    std::string file;  // quoted for DOT
    for (char c : pos[0]) file += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    std::printf("  label=\"lineage of robot %s in %s\";\n", pos[1].c_str(), file.c_str());
    for (const auto& r : line) {
      const auto& p = r.robot.provenance;
      std::printf("  r%llu [label=\"%llu\\nborn %d\\nfitness %.4g\"%s];\n",
                  static_cast<unsigned long long>(p.id), static_cast<unsigned long long>(p.id), p.generation,
                  r.result.score.fitness,
                  r.result.valid ? (p.id == id ? ", penwidth=2" : "") : ", style=dashed");
    }
    for (const auto& r : line) {
      const auto& p = r.robot.provenance;
      std::string ops;
      for (const auto& o : p.operators) ops += (ops.empty() ? "" : " ") + o;
      for (auto q : p.parents)
        std::printf("  r%llu -> r%llu [label=\"%s\"];\n", static_cast<unsigned long long>(q),
                    static_cast<unsigned long long>(p.id), ops.c_str());
    }
    std::printf("}\n");
    return 0;
  }
  std::printf("%8s %5s %12s %10s  %s\n", "id", "born", "parents", "fitness", "operators");
  for (const auto& r : line) {
    const auto& p = r.robot.provenance;
    std::string parents, ops;
    for (auto q : p.parents) parents += (parents.empty() ? "" : ",") + std::to_string(q);
    for (const auto& o : p.operators) ops += (ops.empty() ? "" : " ") + o;
    if (parents.empty()) parents = "-";
    if (ops.empty()) ops = p.origin;
    std::printf("%8llu %5d %12s %10.4f  %s%s\n", static_cast<unsigned long long>(p.id), p.generation,
                parents.c_str(), r.result.score.fitness, ops.c_str(), r.result.valid ? "" : "  [invalid]");
  }
  std::printf("%zu robot(s) in the lineage of %s\n", line.size(), pos[1].c_str());
  return 0;
}

const bool kLineageRegistered =
    registerCommand({"lineage", "ancestors of a robot with their fitness", kLineageUsage, runLineage});

}  // namespace
}  // namespace recolab::cli
