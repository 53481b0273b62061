#!/usr/bin/env bash
# Installs the Debian dependencies (idempotent), configures and builds Parapath
# into build/ (binaries: build/parapath, build/parapath_server).
# Extra arguments go to CMake's configure step, e.g. -DPARAPATH_BUILD_BENCHMARKS=OFF.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/install-node-deps.sh  # npm ci in client/node and tools/buf when stale
BUILD_DIR=${BUILD_DIR:-build}
LAUNCHER=()
if command -v ccache >/dev/null; then
  # ccache (installed by install-deps.sh) makes rebuilds of unchanged sources
  # cheap; CCACHE_BASEDIR lets clones in other folders share its cache.
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-Release} "${LAUNCHER[@]}" "$@" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
