#!/usr/bin/env bash
# Installs the Debian dependencies (idempotent), configures and builds Parapath
# into build/ (binaries: build/parapath, build/parapath_server).
# Extra arguments go to CMake's configure step, e.g. -DPARAPATH_BUILD_BENCHMARKS=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-node-deps.sh  # npm ci in client/node and tools/buf when stale
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-Release} "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
