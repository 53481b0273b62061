#!/usr/bin/env bash
# Builds Parapath with sanitizers and runs tests under them (docs/reliability.md,
# "Sanitizers"):
#
#   scripts/test-sanitizers.sh [asan-core] [asan] [tsan]  (no argument: asan)
#
#   asan-core  build-asan, -DPARAPATH_SANITIZE=address,undefined
#         (AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer; any
#         report fails the test): only the unit tests of core/ and proto/ and
#         the reference tests, ASAN_CORE_TESTS below (no gRPC server or client
#         to build). What .ci/run runs.
#   asan  the same build: every CTest test except those labelled
#         "container" (unit, reference, integration, CLI, polyglot clients).
#   tsan  build-tsan, -DPARAPATH_SANITIZE=thread (ThreadSanitizer): the tests
#         of the project's own concurrency, TSAN_TESTS below.
#
# The compiler is the build's usual one (g++). Debian's gRPC, protobuf and
# Abseil are not instrumented: races inside them are invisible, and the
# suppression files in scripts/sanitizers/ name only their frames, never the
# project's. Prints each stage's time. .ci/run calls it (asan-core) after
# scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

modes=("$@")
if [ "${#modes[@]}" -eq 0 ]; then modes=(asan); fi
for m in "${modes[@]}"; do
  case "$m" in
    asan-core | asan | tsan) ;;
    *) echo "usage: scripts/test-sanitizers.sh [asan-core] [asan] [tsan]" >&2; exit 2 ;;
  esac
done

# The project's own concurrency: the pool, the mapper, plans on a pool, the
# metrics, the scene store and the client's scene-id cache. Not the gRPC
# server and client tests: Debian's gRPC is not built with TSan, and its
# threads hand memory to each other through synchronisation TSan cannot see
# (docs/reliability.md, "Sanitizers": thousands of reports, none in the
# project's own synchronisation).
TSAN_TESTS=(thread_pool_test cps_mapper_test determinism_test planner_test planner3_test
  first_found_test metrics_test lru_store_test scene_id_cache_test)
ASAN_CORE_TESTS=(geometry_test interval_set_test polynomial_test quadratic_bezier_test
  thread_pool_test query_frame_test robot_offset_test path_verifier_test
  scene_validation_test cps_test planner_test scene_test slice_kernel_test
  cps_mapper_test convert_test json_test kernel_agreement_test paper_formulas_test
  metamorphic_test determinism_test degenerate_geometry_test fuzz_findings_test
  first_found_test first_found_agreement_test
  chain_planner_test heading_agreement_test curvature_agreement_test planner3_test
  planner3_agreement_test convert3_test shortest_merge_test ellipse_filter_test
  blocker_bound_test lazy_shortest_agreement_test)

# ^(a|b|...)$ for ctest -R.
exact_regex() {
  local IFS='|'
  echo "^($*)\$"
}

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
    -DPARAPATH_BUILD_BENCHMARKS=OFF -DCMAKE_C_COMPILER_LAUNCHER=ccache \
    -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
  # shellcheck disable=SC2086  # a list of targets
  cmake --build "$dir" -j"$jobs" --target $targets
  t1=$(date +%s)
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" "$@"
  t2=$(date +%s)
  echo "== $dir: build $((t1 - t0)) s, tests $((t2 - t1)) s"
}

for m in "${modes[@]}"; do
  case "$m" in
    asan-core)
      echo "== ASan + UBSan (build-asan): ${ASAN_CORE_TESTS[*]}"
      export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1"
      export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
      export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
      build_and_test build-asan address,undefined "${ASAN_CORE_TESTS[*]}" \
        -R "$(exact_regex "${ASAN_CORE_TESTS[@]}")"
      ;;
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
