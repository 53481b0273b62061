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
# The C++ sources (*.h, *.cc), or those under $1: git's tracked files in a git
# checkout, else (no git installed, as in a minimal container, or a source
# tarball) every such file outside build folders, .git, tools/ and
# node_modules, which are the same files in a clean clone.
cxx_files() {
  if command -v git >/dev/null && git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files ${1:+"$1/"}'*.h' ${1:+"$1/"}'*.cc'
  else
    find "${1:-.}" \( -path './build*' -o -name .git -o -path ./tools -o -name node_modules \) \
      -prune -o -type f \( -name '*.h' -o -name '*.cc' \) -print | sed 's|^\./||' | sort
  fi
}
echo "== clang-format check"
cxx_files | xargs clang-format --dry-run -Werror
echo "== clang-tidy core/"
cxx_files core | grep '\.cc$' | xargs -P"$(nproc)" -n1 clang-tidy -p "$BUILD_DIR" --quiet \
  --warnings-as-errors='*'
echo "== buf lint and buf breaking proto/ (scripts/buf-check.sh)"
# STANDARD lint with no exceptions, and no breaking change against the
# committed v1 image (proto/v1-image.binpb); skipped (exit 77, with a message)
# when buf, node, protoc or the googleapis protos are missing.
buf_status=0
scripts/buf-check.sh || buf_status=$?
if [ "$buf_status" -ne 0 ] && [ "$buf_status" -ne 77 ]; then exit 1; fi
echo "== ctest"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
