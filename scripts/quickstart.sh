#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is needed, build,
# then plan the bundled example and print the result.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
echo "== parapath plan examples/two_boxes.request.json"
build/parapath plan examples/two_boxes.request.json
