#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# recolab-cli completion bash: the script completes commands, benchmark targets, subcommand words and options
# the way a user types them (COMP_WORDS as bash sets them), and file names elsewhere.
set -euo pipefail

CLI=${RECOLAB_CLI:?RECOLAB_CLI must point at recolab-cli}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/recolab-completion-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$CLI" completion bash > completion.bash
bash -n completion.bash || fail "the completion script does not parse"
# shellcheck disable=SC1091
source completion.bash
complete -p recolab-cli | grep -q -- "-F _recolab_cli" || fail "recolab-cli has no completion function"

# Completes the last word of "$@" as typed after recolab-cli; prints COMPREPLY one per line.
complete_line() {
  COMP_WORDS=(recolab-cli "$@")
  COMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 ))
  COMPREPLY=()
  _recolab_cli
  printf '%s\n' "${COMPREPLY[@]}"
}
expect() {  # WORD -- LINE...: WORD is among the completions of LINE
  local want=$1
  shift 2
  # grep reads everything (no -q): with pipefail, a grep that quits early would fail the pipe (SIGPIPE).
  complete_line "$@" | grep -x -- "$want" > /dev/null || fail "'recolab-cli $*' does not offer '$want': $(complete_line "$@" | tr '\n' ' ')"
}
expect evolve -- ev
expect study -- st
expect stats -- st
expect --version -- --v
expect --preset -- evolve --pr
expect --no-learning -- evolve --no
expect --list -- study studies/x.json --li
expect report -- study re
expect --stl -- export robot.json --s
expect sim -- bench s
expect --seconds -- bench sim --sec
expect --episodes -- bench learn --ep
expect bash -- completion ''
expect resume -- help res
[[ -z $(complete_line evolve --nosuchoption) ]] || fail "an unknown option was completed"
touch robot-file.json
expect robot-file.json -- simulate robot-f
echo "ok: commands, benchmark targets, subcommand words, options and file names complete"
