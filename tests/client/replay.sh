#!/usr/bin/env bash
# A journal replay reproduces the run: a stepped server takes a scripted session (steps, stance
# edits, resets) with --journal, then `corniche-server --replay` must end on the same state hash
# (it exits 1 when the final state differs from the journal's).
# Usage: replay.sh BIN_DIR DOMAIN SCRIPT [server flags...]
set -uo pipefail
bin=$1 domain=$2 script=$3
shift 3
dir=$(mktemp -d)
"$(dirname "$0")/run_scenario.sh" "$bin" "$domain" "$script" --journal "$dir/journal.jsonl" \
  --report "$dir/original.json" "$@" || { echo "the recorded session failed"; exit 1; }
tail -1 "$dir/journal.jsonl"
"$bin/corniche-server" --replay "$dir/journal.jsonl" --domain "$domain" --instance "replay$domain" \
  --http 0 --report "$dir/replay.json" "$@"
status=$?
grep -h state_hash "$dir/original.json" "$dir/replay.json"
rm -rf "$dir"
exit "$status"
