#!/usr/bin/env bash
# Runs a scenario as a user would: starts corniche-server, runs `corniche run SCRIPT` against it,
# then stops the server with SIGTERM and requires a clean exit.
# Usage: run_scenario.sh BIN_DIR DOMAIN SCRIPT [server flags...]
set -uo pipefail
bin=$1 domain=$2 script=$3
shift 3
export CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>'
instance="scenario$domain"
log=$(mktemp)
"$bin/corniche-server" --instance "$instance" --domain "$domain" --http 0 "$@" >"$log" 2>&1 &
server=$!
"$bin/corniche" --server "$instance" --domain "$domain" --timeout 20 run "$script"
status=$?
kill -TERM "$server" 2>/dev/null
wait "$server"
server_status=$?
if [ "$server_status" -ne 0 ]; then
  echo "corniche-server exited with $server_status:"; cat "$log"
  [ "$status" -eq 0 ] && status=1
fi
rm -f "$log"
exit "$status"
