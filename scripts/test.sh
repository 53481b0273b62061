#!/usr/bin/env bash
# Installs, builds and runs the whole test suite: unit, reference (brute force),
# integration tests, the format check and clang-tidy on core/. Tests that need ../shared/scenes
# skip with a message when it is absent.
# The test-only tools (podman, runc, debootstrap, nginx) come from
# scripts/install-test-deps.sh: the scale-out test runs nginx, and the
# container test (CTest label "container") builds and runs docker/Dockerfile's
# image with podman; it takes minutes when the sources changed since its last
# build (seconds otherwise). Without root or podman it skips.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
scripts/install-test-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
echo "== clang-format check"
git ls-files '*.h' '*.cc' | xargs clang-format --dry-run -Werror
echo "== clang-tidy core/"
git ls-files 'core/*.cc' | xargs -P"$(nproc)" -n1 clang-tidy -p "$BUILD_DIR" --quiet \
  --warnings-as-errors='*'
echo "== buf lint proto/"
if [ -x tools/buf/node_modules/.bin/buf ] && command -v node >/dev/null; then
  # (buf 1.76 always warns that the DEFAULT category is now called STANDARD.)
  if ! lint=$(cd proto && ../tools/buf/node_modules/.bin/buf lint 2>&1); then
    echo "$lint"
    exit 1
  fi
else
  echo "skipped: buf (tools/buf, installed by scripts/install-node-deps.sh) or node is missing"
fi
echo "== ctest"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
