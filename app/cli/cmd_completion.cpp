// SPDX-License-Identifier: GPL-3.0-or-later
// recolab-cli completion bash: a bash completion script for recolab-cli, written from the registered
// commands and the options their --help texts list, so it never drifts from the code.

#include <iostream>
#include <regex>
#include <set>

#include "bench.hpp"
#include "cli.hpp"
#include "recolab/common/paths.hpp"

namespace recolab::cli {
namespace {

// Every option a help text names: "--name" (and "-o"), in the order first seen.
std::vector<std::string> optionsIn(const std::string& usage) {
  static const std::regex option(R"((^|[\s\[|(])(--[a-z][a-z0-9-]*|-[a-zA-Z])(?=[\s=\]|,)]|$))");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (auto it = std::sregex_iterator(usage.begin(), usage.end(), option); it != std::sregex_iterator();
       ++it) {
    const std::string o = (*it)[2].str();
    if (seen.insert(o).second) out.push_back(o);
  }
  if (seen.insert("--help").second) out.push_back("--help");
  if (seen.insert("--lenient").second) out.push_back("--lenient");
  return out;
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

void writeBash(std::ostream& out) {
  std::vector<std::string> names = commands().names();
  names.push_back("help");
  out << "# bash completion for recolab-cli " << version() << " (written by 'recolab-cli completion bash')\n"
      << "_recolab_cli() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]:-} cmd=${COMP_WORDS[1]:-} sub=${COMP_WORDS[2]:-}\n"
      << "  if (( COMP_CWORD == 1 )); then\n"
      << "    COMPREPLY=($(compgen -W '" << joined(names) << " --help --version' -- \"$cur\"))\n"
      << "    return\n"
      << "  fi\n"
      << "  local words=''\n"
      << "  case $cmd in\n";
  for (const auto& c : commands().entries()) {
    const std::string& name = c.name;
    if (name == "bench") continue;
    std::vector<std::string> words = optionsIn(c.help());
    // Words a command takes in place of a file: `study report DIR`, `completion bash`.
    if (name == "study") words.insert(words.begin(), "report");
    if (name == "completion") words.insert(words.begin(), "bash");
    out << "    " << name << ") words='" << joined(words) << "' ;;\n";
  }
  // bench TARGET: the targets, then each target's own options.
  const std::vector<Benchmark> all = benchmarks().entries();
  std::vector<std::string> targets;
  targets.reserve(all.size());
  for (const auto& b : all) targets.push_back(b.name);
  out << "    bench)\n"
      << "      if (( COMP_CWORD == 2 )); then words='" << joined(targets) << "'; else\n"
      << "        case $sub in\n";
  for (const auto& b : all)
    out << "          " << b.name << ") words='" << joined(optionsIn(b.usage)) << "' ;;\n";
  out << "        esac\n"
      << "      fi ;;\n"
      << "    help) (( COMP_CWORD == 2 )) && words='" << joined(names) << "' ;;\n"
      << "  esac\n"
      << "  if [[ $cur == -* || -z $words ]]; then\n"
      << "    COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n"
      << "  else\n"
      << "    COMPREPLY=($(compgen -W \"$words\" -- \"$cur\") $(compgen -f -- \"$cur\"))\n"
      << "  fi\n"
      << "}\n"
      << "complete -o filenames -F _recolab_cli recolab-cli\n";
}

const char* kCompletionUsage =
    "usage: recolab-cli completion bash\n"
    "\n"
    "Prints a bash completion script for recolab-cli: its commands, the benchmarks, and each command's\n"
    "options as its --help lists them; other words complete as file names. The Debian package installs it\n"
    "(/usr/share/bash-completion/completions/recolab-cli); from a build tree:\n"
    "  source <(recolab-cli completion bash)\n";

int runCompletion(Args& args) {
  const auto pos = args.positionals();
  args.finish();
  if (pos.size() != 1 || pos[0] != "bash") throw UsageError("expected the shell: bash");
  writeBash(std::cout);
  return 0;
}

const bool kCompletionRegistered = registerCommand(
    {"completion", "print a bash completion script for recolab-cli", kCompletionUsage, runCompletion});

}  // namespace
}  // namespace recolab::cli
