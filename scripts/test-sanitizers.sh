#!/usr/bin/env bash
# Builds Parapath with sanitizers and runs tests under them (docs/reliability.md,
# "Sanitizers"):
#
#   scripts/test-sanitizers.sh [asan] [tsan]     (no argument: asan)
#
#   asan  build-asan, -DPARAPATH_SANITIZE=address,undefined (AddressSanitizer,
#         LeakSanitizer, UndefinedBehaviorSanitizer; any report fails the
#         test): every CTest test except those labelled "container".
#   tsan  build-tsan, -DPARAPATH_SANITIZE=thread (ThreadSanitizer): the tests
#         of the thread pool, the mapper and the server, TSAN_TESTS below.
#
# The compiler is the build's usual one (g++). Debian's gRPC, protobuf and
# Abseil are not instrumented: races inside them are invisible, and the
# suppression files in scripts/sanitizers/ name only their frames, never the
# project's. Prints each stage's time. .ci/run calls it after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

modes=("$@")
if [ "${#modes[@]}" -eq 0 ]; then modes=(asan); fi
for m in "${modes[@]}"; do
  case "$m" in
    asan | tsan) ;;
    *) echo "usage: scripts/test-sanitizers.sh [asan] [tsan]" >&2; exit 2 ;;
  esac
done

TSAN_TESTS=(thread_pool_test cps_mapper_test determinism_test service_test client_test)

scripts/install-deps.sh >/dev/null
jobs=$(nproc)
supp=$PWD/scripts/sanitizers

# build_and_test DIR SANITIZE TARGETS CTEST_ARGS...: TARGETS "all" or a list.
build_and_test() {
  local dir=$1 sanitize=$2 targets=$3
  shift 3
  local t0 t1 t2
  t0=$(date +%s)
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPARAPATH_SANITIZE="$sanitize" \
    -DPARAPATH_BUILD_BENCHMARKS=OFF >/dev/null
  # shellcheck disable=SC2086  # a list of targets
  cmake --build "$dir" -j"$jobs" --target $targets
  t1=$(date +%s)
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" "$@"
  t2=$(date +%s)
  echo "== $dir: build $((t1 - t0)) s, tests $((t2 - t1)) s"
}

for m in "${modes[@]}"; do
  case "$m" in
    asan)
      echo "== ASan + UBSan (build-asan)"
      export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1"
      export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
      export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
      build_and_test build-asan address,undefined all -LE container
      ;;
    tsan)
      echo "== TSan (build-tsan): ${TSAN_TESTS[*]}"
      export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
      regex="^($(
        IFS='|'
        echo "${TSAN_TESTS[*]}"
      ))\$"
      build_and_test build-tsan thread "${TSAN_TESTS[*]}" -R "$regex"
      ;;
  esac
done
