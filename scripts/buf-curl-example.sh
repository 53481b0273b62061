#!/usr/bin/env bash
# Calls a parapath_server with `buf curl`, a generic gRPC client that learns
# the API from the server's reflection service (no .proto files, no stubs):
# lists the services, then plans REQUEST.json with PlannerService.PlanPath.
#
#   scripts/buf-curl-example.sh [--server HOST:PORT] [REQUEST.json]
#
# Without --server it starts build/parapath_server (BUILD_DIR) on a free
# loopback port and stops it afterwards. REQUEST.json defaults to
# examples/two_boxes.request.json. buf is the pinned npm package in tools/buf
# (scripts/install-node-deps.sh installs it; $BUF overrides). By hand:
#
#   tools/buf/node_modules/.bin/buf curl --protocol grpc --http2-prior-knowledge \
#       --list-services http://127.0.0.1:50051
#   tools/buf/node_modules/.bin/buf curl --protocol grpc --http2-prior-knowledge \
#       -d @examples/two_boxes.request.json http://127.0.0.1:50051/parapath.v1.PlannerService/PlanPath
#
# buf curl prints the protobuf JSON mapping with lowerCamelCase names
# (maxCurvature), omits fields at their defaults and quotes 64-bit integers;
# `parapath plan` and the sample clients print the proto field names
# (max_curvature). Both forms are the same message, and -d accepts either.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
BUF=${BUF:-tools/buf/node_modules/.bin/buf}

address=""
request=examples/two_boxes.request.json
while [ $# -gt 0 ]; do
  case "$1" in
    --server) address=$2; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) request=$1; shift ;;
  esac
done

if [ ! -x "$BUF" ] && ! command -v "$BUF" >/dev/null; then
  echo "buf-curl-example: no buf at $BUF: run scripts/install-node-deps.sh" >&2
  exit 1
fi

if [ -z "$address" ]; then
  log=$(mktemp)
  "$BUILD_DIR/parapath_server" --listen 127.0.0.1:0 --log-level warn >"$log" 2>&1 &
  server=$!
  trap 'kill -TERM "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -f "$log"' EXIT
  for _ in $(seq 100); do
    grep -q 'listening on' "$log" && break
    kill -0 "$server" 2>/dev/null || { cat "$log" >&2; exit 1; }
    sleep 0.1
  done
  address=$(grep -o 'listening on [0-9.]*:[0-9]*' "$log" | awk '{print $3}')
  echo "== parapath_server listening on $address"
fi

echo "== buf curl --list-services http://$address"
"$BUF" curl --protocol grpc --http2-prior-knowledge --list-services "http://$address"
echo "== buf curl -d @$request http://$address/parapath.v1.PlannerService/PlanPath"
"$BUF" curl --protocol grpc --http2-prior-knowledge -d "@$request" \
  "http://$address/parapath.v1.PlannerService/PlanPath"
