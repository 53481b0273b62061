#!/usr/bin/env bash
# The mapper's 2-thread speed-up, measured as alternating pairs: each round
# times BM_Mapper/<scene>/1 and then BM_Mapper/<scene>/2 (kernel_benchmark,
# --benchmark_min_time per run), so that a drift of the host's speed between
# minutes does not land on one side. Prints each round's ratio and the median.
#
#   scripts/bench-thread-ratio.sh [ROUNDS] [BUILD_DIR]   (defaults: 5, build)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-5}
bench=${2:-build}/tests/kernel_benchmark
[ -x "$bench" ] || { echo "no $bench: build with PARAPATH_BUILD_BENCHMARKS=ON" >&2; exit 2; }
echo "$(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg)"
for scene in RandomPolygons Synthetic10k; do
  ratios=()
  for ((r = 1; r <= rounds; ++r)); do
    ms=()
    for t in 1 2; do
      ms+=("$("$bench" --benchmark_filter="^BM_Mapper/$scene/$t/" --benchmark_min_time=0.5 \
        --benchmark_format=csv 2>/dev/null | awk -F, '/^"?BM_Mapper/ {print $3}')")
    done
    [ -n "${ms[0]}" ] || { echo "$scene: not available (../shared/scenes absent?)"; break; }
    ratio=$(awk -v a="${ms[0]}" -v b="${ms[1]}" 'BEGIN {printf "%.3f", a / b}')
    ratios+=("$ratio")
    echo "$scene round $r: 1 thread ${ms[0]} ms, 2 threads ${ms[1]} ms, ratio $ratio"
  done
  if [ "${#ratios[@]}" -gt 0 ]; then
    echo "$scene: median ratio $(printf '%s\n' "${ratios[@]}" | sort -n |
      awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}')"
  fi
done
echo "$(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg)"
