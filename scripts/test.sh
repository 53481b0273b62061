#!/usr/bin/env bash
# Installs, builds and runs the whole test suite: unit, reference (brute force),
# integration tests, the format check and clang-tidy on core/. Tests that need ../shared/scenes
# skip with a message when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
echo "== clang-format check"
git ls-files '*.h' '*.cc' | xargs clang-format --dry-run -Werror
echo "== clang-tidy core/"
git ls-files 'core/*.cc' | xargs -P"$(nproc)" -n1 clang-tidy -p "$BUILD_DIR" --quiet \
  --warnings-as-errors='*'
echo "== ctest"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
