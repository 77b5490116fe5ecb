#!/usr/bin/env bash
# compare_binaries.sh: time two builds of a bench driver against each other on a machine whose
# speed drifts (a VM with fast and slow states): runs A and B in turn, the order swapped every
# pair (A B, B A, ...), and prints each pair's B/A particle-steps/s, their median, and how many
# pairs B won. Adjacent runs share the machine's state far more often than runs minutes apart.
# Never fails on time (docs/performance.md, "Session 7").
#
# Usage: bench/compare_binaries.sh A B PAIRS [driver options...]
#   e.g. bench/compare_binaries.sh old/bench_dem_throughput new/bench_dem_throughput 8 \
#          --input bed.xyzr --steps 300 --warmup 20 --threads 1
# A and B must print "<number> particle-steps/s wall" (bench_dem_throughput does).
# PIN=N in the environment runs both on CPU N (taskset -c): for one-thread runs on a VM whose
# vCPUs differ in speed (docs/performance.md, "Session 17"), a pair must not straddle two.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,13p' "$0"
  exit 2
fi
a_bin=$1
b_bin=$2
pairs=$3
shift 3
case $pairs in '' | *[!0-9]*) echo "PAIRS must be a positive integer, got '$pairs'" >&2; exit 2 ;; esac
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
pin=()
if [ -n "${PIN:-}" ]; then
  case $PIN in *[!0-9]*) echo "PIN must be a CPU number, got '$PIN'" >&2; exit 2 ;; esac
  pin=(taskset -c "$PIN")
fi

rate() {
  local out
  out=$("${pin[@]}" "$@" 2>&1) || { echo "run failed: $*" >&2; echo "$out" >&2; exit 1; }
  echo "$out" | grep -o '[0-9.e+-]* particle-steps/s wall' | head -1 | cut -d' ' -f1
}

ratios=()
for p in $(seq 1 "$pairs"); do
  if [ $((p % 2)) -eq 1 ]; then
    a=$(rate "$a_bin" "$@")
    b=$(rate "$b_bin" "$@")
  else
    b=$(rate "$b_bin" "$@")
    a=$(rate "$a_bin" "$@")
  fi
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.4f", b / a }')
  ratios+=("$ratio")
  echo "pair $p: A $a  B $b  B/A $ratio"
done
printf '%s\n' "${ratios[@]}" | sort -g | awk '
  { v[NR] = $1; if ($1 > 1) won++ }
  END {
    median = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
    printf "median B/A %.4f (min %.4f, max %.4f); B faster in %d of %d pairs\n", median, v[1], v[NR], won, NR
    printf "{\"median_b_over_a\": %.4f, \"min\": %.4f, \"max\": %.4f, \"b_faster\": %d, \"pairs\": %d}\n", median, v[1], v[NR], won, NR
  }'
