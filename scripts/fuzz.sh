#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/) into build-fuzz with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer, and runs one of them:
#
#   scripts/fuzz.sh TARGET SECONDS [LIBFUZZER_FLAG...]
#
# TARGET: plan_request, slice_kernel or bezier_segment (fuzz_ prefix optional).
# The corpus grows in build-fuzz/fuzz/corpus/TARGET, starting from the seeds
# that make_corpus writes from examples/ (build-fuzz/fuzz/seeds/TARGET).
# Crashes land in build-fuzz/fuzz/artifacts/TARGET/, the whole log in
# build-fuzz/fuzz/logs/TARGET.log; the final stats are printed. The exit status
# is libFuzzer's: 0 when nothing was found. docs/reliability.md has the runs.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { echo "usage: scripts/fuzz.sh plan_request|slice_kernel|bezier_segment SECONDS [FLAG...]" >&2; }
if [ $# -lt 2 ]; then usage; exit 2; fi
name=${1#fuzz_}
seconds=$2
shift 2
case "$name" in
  plan_request | slice_kernel | bezier_segment) ;;
  *) usage; exit 2 ;;
esac

# The build's packages, plus clang and its runtimes (libFuzzer, the sanitizers).
scripts/install-deps.sh --build-only
FUZZ_PACKAGES=(clang libclang-rt-14-dev)
missing=()
for p in "${FUZZ_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
cmake -S . -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPARAPATH_BUILD_FUZZ=ON -DPARAPATH_BUILD_TESTS=OFF -DPARAPATH_BUILD_BENCHMARKS=OFF \
  -DPARAPATH_SANITIZE=address,undefined >/dev/null
cmake --build "$BUILD_DIR" --target "fuzz_$name" -j"$(nproc)"

dir=$BUILD_DIR/fuzz
mkdir -p "$dir/corpus/$name" "$dir/artifacts/$name" "$dir/logs"
log=$dir/logs/$name.log
echo "== fuzz_$name for ${seconds}s (log: $log)"
status=0
"$dir/fuzz_$name" "$dir/corpus/$name" "$dir/seeds/$name" \
  -max_total_time="$seconds" -print_final_stats=1 -timeout=25 -rss_limit_mb=2048 \
  -artifact_prefix="$dir/artifacts/$name/" "$@" >"$log" 2>&1 || status=$?
grep -E '^(stat::|SUMMARY|artifact_prefix|Test unit written)|check failed|ERROR:' "$log" || true
# libFuzzer's last status line: coverage, features and the in-memory corpus.
grep -E '^#[0-9]+' "$log" | tail -1 || true
echo "corpus dir: $(find "$dir/corpus/$name" -type f | wc -l) files," \
  "$(find "$dir/corpus/$name" -type f -printf '%s\n' | awk '{s += $1} END {print s + 0}')" \
  "bytes; artifacts: $(find "$dir/artifacts/$name" -type f | wc -l); exit status $status"
exit "$status"
