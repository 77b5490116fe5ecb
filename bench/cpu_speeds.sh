#!/usr/bin/env bash
# cpu_speeds.sh: how fast each CPU this script may use runs one DEM thread right now. Runs
# bench_dem_throughput --threads 1 pinned (taskset -c) to each CPU in turn, ROUNDS times, and
# prints each CPU's particle-steps/s, and the slowest CPU's median over the fastest's. On a VM
# the vCPUs can differ by 30-40 %, and which one is slow can change within minutes
# (docs/performance.md, "Session 17"): check before quoting a one-thread figure, and pin
# one-thread comparisons (bench/compare_binaries.sh PIN=N, race_liggghts.sh --pin).
# Never fails on time.
#
# Usage: bench/cpu_speeds.sh DRIVER ROUNDS [driver options...]
#   e.g. bench/cpu_speeds.sh build/bench/bench_dem_throughput 3 --input bed.xyzr --steps 300 --warmup 50
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,11p' "$0"; exit 2; }
driver=$1 rounds=$2
shift 2
case $rounds in '' | *[!0-9]* | 0) echo "ROUNDS must be a positive integer, got '$rounds'" >&2; exit 2 ;; esac
command -v taskset >/dev/null 2>&1 || { echo "cpu_speeds.sh needs taskset (util-linux)" >&2; exit 2; }
cpus=()
for range in $(taskset -cp $$ | sed 's/.*: *//' | tr ',' ' '); do cpus+=($(seq "${range%-*}" "${range#*-}")); done
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
declare -A runs
for r in $(seq 1 "$rounds"); do
  for c in "${cpus[@]}"; do
    out=$(OMP_NUM_THREADS=1 taskset -c "$c" "$driver" --threads 1 "$@" 2>&1) ||
      { echo "run failed on CPU $c: $driver --threads 1 $*" >&2; echo "$out" >&2; exit 1; }
    v=$(echo "$out" | grep -o '[0-9.e+-]* particle-steps/s wall' | head -1 | cut -d' ' -f1)
    [ -n "$v" ] || { echo "no 'particle-steps/s wall' figure from $driver" >&2; exit 1; }
    runs[$c]="${runs[$c]:-} $v"
    echo "round $r  CPU $c: $v particle-steps/s"
  done
done
for c in "${cpus[@]}"; do echo "$c ${runs[$c]}"; done | awk '
  { n = split($0, f, " "); m = n - 1
    for (i = 2; i <= n; ++i) v[i - 1] = f[i]
    for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    med = (m % 2) ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2
    printf "CPU %s: median %.4g particle-steps/s over %d runs\n", f[1], med, m
    cpu[NR] = f[1]; median[NR] = med }
  END {
    lo = 1; hi = 1
    for (i = 2; i <= NR; ++i) { if (median[i] < median[lo]) lo = i; if (median[i] > median[hi]) hi = i }
    printf "slowest (CPU %s) over fastest (CPU %s): %.3f\n", cpu[lo], cpu[hi], median[lo] / median[hi]
    printf "{\"bench\": \"cpu_speeds\", \"slowest_cpu\": %s, \"fastest_cpu\": %s, \"slowest_over_fastest\": %.4f}\n", cpu[lo], cpu[hi], median[lo] / median[hi]
  }'
