#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is needed, build,
# start parapath_server on a free loopback port, plan the bundled example
# through it with the parapath CLI (a gRPC client), print the result, and stop
# the server with SIGTERM.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}

log=$(mktemp)
"$BUILD_DIR/parapath_server" --listen 127.0.0.1:0 --log-level warn >"$log" 2>&1 &
server=$!
trap 'kill -TERM "$server" 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 100); do
  grep -q 'listening on' "$log" && break
  kill -0 "$server" 2>/dev/null || { cat "$log"; exit 1; }
  sleep 0.1
done
address=$(grep -o 'listening on [0-9.]*:[0-9]*' "$log" | awk '{print $3}')
echo "== parapath_server listening on $address"
echo "== parapath plan examples/two_boxes.request.json --server $address"
"$BUILD_DIR/parapath" plan examples/two_boxes.request.json --server "$address"
kill -TERM "$server"
wait "$server" && status=0 || status=$?
trap 'rm -f "$log"' EXIT
echo "== parapath_server stopped (exit $status)"
exit "$status"
