#!/usr/bin/env bash
# race_liggghts.sh: race fluidbed's DEM engine against LIGGGHTS 3.8 (Debian package) on the
# paper's dense settled bed, alternating runs on 1 and 2 cores, and print particle-steps/s.
#
# Scene (issue 6 "The race"; paper Table 1): d = 0.15 +- 0.00625 mm uniform, rho 1000 kg/m^3,
# E 1.2e8 Pa, nu 0.3, e 0.986, mu 0.1; Hertz + Mindlin tangential history + Tsuji/LIGGGHTS
# viscoelastic damping; box 5.4 mm (x) x H (y, vertical, gravity -y 9.81) x 1.25 mm (z) with
# six walls; dt 3.25e-7 s. See bench/peers/README.md and docs/peers.md.
#
# Usage: bench/peers/race_liggghts.sh [options]
#   --state FILE        particle state (fluidbed simple format); default: generate + settle
#   --particles N       particles when generating (default 107800)
#   --height H          box height in m when generating (default 0.1248 = 208 x 0.6 mm)
#   --seed S            generator seed (default 1)
#   --settle-steps S    LIGGGHTS settle steps for a generated start (default 10000; 0 = none)
#   --settle-e E        temporary restitution during the settle (default 0.5)
#   --steps S           timed steps per run (default 2000)
#   --warmup S          untimed steps before the timed run (default 200)
#   --rounds R          alternating rounds per core count (default 3)
#   --cores "1 2"       core counts (LIGGGHTS: mpirun -np C; fluidbed: --threads C)
#   --skin M            neighbour skin in m for both engines (default 2.875e-5 = 0.4 r_min,
#                       fluidbed's own default; passed to fluidbed as --skin when it has one)
#   --pin CPU|rounds|none  where both engines' 1-core runs go (taskset -c): one CPU; "rounds"
#                       (default): round r on the r-th CPU this script may run on, both engines
#                       on the same one; "none": wherever the kernel puts them. The vCPUs of a
#                       VM can differ in speed, and which one is slow can change within minutes
#                       (docs/performance.md "Session 17": 30-40 % on the 2-vCPU VM), so an unpinned
#                       pair of runs may be timed on different ones
#   --workdir DIR       outputs (default <repo>/build-peers/race)
#   --fluidbed BIN      fluidbed driver (default <repo>/build/bench/bench_dem_throughput)
#   --no-install        do not apt-get install liggghts / openmpi-bin when missing
#   --force             regenerate and resettle even if a cached state exists
# Smoke test: bench/peers/race_liggghts.sh --particles 10000 --steps 200 --rounds 1 --settle-steps 1000
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
PY=python3
PEERS="$HERE/peers.py"
TMPL="$HERE/decks/race.in.tmpl"

STATE="" PARTICLES=107800 HEIGHT=0.1248 SEED=1 SETTLE_STEPS=10000 SETTLE_E=0.5
STEPS=2000 WARMUP=200 ROUNDS=3 CORES="1 2" SKIN=2.875e-5
WORKDIR="$ROOT/build-peers/race" FLUIDBED="$ROOT/build/bench/bench_dem_throughput"
INSTALL=1 FORCE=0 PIN=rounds

# Table 1 material and the paper's step (not options: the race is for this scene)
YOUNGS=1.2e8 POISSON=0.3 REST=0.986 MU=0.1 DT=3.25e-7 DENSITY=1000
WALL_E=1.2e14   # walls: type 2 with E = 1e6 x E_particle, i.e. rigid to 1e-6 (fluidbed: rigid walls)

die() { echo "race_liggghts.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --state) STATE="$2"; shift 2;;
    --particles) PARTICLES="$2"; shift 2;;
    --height) HEIGHT="$2"; shift 2;;
    --seed) SEED="$2"; shift 2;;
    --settle-steps) SETTLE_STEPS="$2"; shift 2;;
    --settle-e) SETTLE_E="$2"; shift 2;;
    --steps) STEPS="$2"; shift 2;;
    --warmup) WARMUP="$2"; shift 2;;
    --rounds) ROUNDS="$2"; shift 2;;
    --cores) CORES="$2"; shift 2;;
    --skin) SKIN="$2"; shift 2;;
    --pin) PIN="$2"; shift 2;;
    --workdir) WORKDIR="$2"; shift 2;;
    --fluidbed) FLUIDBED="$2"; shift 2;;
    --no-install) INSTALL=0; shift;;
    --force) FORCE=1; shift;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0;;
    *) die "unknown option '$1' (try --help)";;
  esac
done
for v in PARTICLES STEPS WARMUP ROUNDS SETTLE_STEPS SEED; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || die "--${v,,} must be a non-negative integer, got '${!v}'"
done
[ "$STEPS" -gt 0 ] || die "--steps must be > 0"
[ "$ROUNDS" -gt 0 ] || die "--rounds must be > 0"

# ------------------------------------------------------------------ 1. LIGGGHTS and MPI
need=()
command -v liggghts >/dev/null 2>&1 || need+=(liggghts)
command -v mpirun >/dev/null 2>&1 || need+=(openmpi-bin)
if [ ${#need[@]} -gt 0 ]; then
  [ "$INSTALL" = 1 ] || die "missing ${need[*]} and --no-install given"
  echo "== installing ${need[*]} (Debian packages)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
MPIRUN=(mpirun)
[ "$(id -u)" = 0 ] && MPIRUN+=(--allow-run-as-root)
mkdir -p "$WORKDIR"
WORKDIR=$(cd "$WORKDIR" && pwd)
if [ -n "$STATE" ]; then [ -s "$STATE" ] || die "state file '$STATE' not found"; STATE=$(cd "$(dirname "$STATE")" && pwd)/$(basename "$STATE"); fi
CPU=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)
VER=$( (liggghts -h 2>/dev/null || true) | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*' || true)
echo "== machine: $(nproc) cores, ${CPU:-unknown CPU}; ${VER:-LIGGGHTS}; $(date -u +%Y-%m-%dT%H:%MZ)"

# The 1-core runs' CPUs (--pin): pin_cpu ROUND prints the round's CPU, or nothing (unpinned).
PIN_CPUS=()
if [ "$PIN" != none ]; then
  command -v taskset >/dev/null 2>&1 || die "--pin needs taskset (util-linux); --pin none runs unpinned"
  if [ "$PIN" = rounds ]; then
    for range in $(taskset -cp $$ | sed 's/.*: *//' | tr ',' ' '); do
      PIN_CPUS+=($(seq "${range%-*}" "${range#*-}"))
    done
  else
    [[ "$PIN" =~ ^[0-9]+$ ]] || die "--pin '$PIN': a CPU number, rounds or none"
    PIN_CPUS=("$PIN")
  fi
  echo "== 1-core runs of both engines pinned, round by round, to CPU(s) ${PIN_CPUS[*]} (--pin $PIN)"
fi
pin_cpu() { [ ${#PIN_CPUS[@]} -gt 0 ] && echo "${PIN_CPUS[$(( ($1 - 1) % ${#PIN_CPUS[@]} ))]}" || true; }

# liggghts_run NP DECK LOG [CPU]: run the deck on NP processes (NP=1: no mpirun; on CPU if given)
liggghts_run() {
  local np=$1 deck=$2 log=$3 cpu=${4:-}
  if [ "$np" = 1 ]; then
    local pin=(); [ -n "$cpu" ] && pin=(taskset -c "$cpu")
    (cd "$WORKDIR" && "${pin[@]}" liggghts -in "$deck" -log none) >"$log" 2>&1
  else
    (cd "$WORKDIR" && "${MPIRUN[@]}" -np "$np" liggghts -in "$deck" -log none) >"$log" 2>&1
  fi || { tail -20 "$log" >&2; die "LIGGGHTS failed (log: $log)"; }
}

# write_deck OUT DATA NP REST EXTRA BODY THERMO: fill the deck template
write_deck() {
  local out=$1 data=$2 np=$3 rest=$4 extra=$5 body=$6 thermo=$7
  read -r XLO XHI YLO YHI ZLO ZHI < "$data.box"
  "$PY" "$PEERS" deck "$TMPL" "$out" procgrid="$np 1 1" data="$data" skin="$SKIN" \
    youngs="$YOUNGS" wallE="$WALL_E" poisson="$POISSON" rest="$rest" mu="$MU" dt="$DT" \
    xlo="$XLO" xhi="$XHI" ylo="$YLO" yhi="$YHI" zlo="$ZLO" zhi="$ZHI" thermo="$thermo" \
    extra="$extra" body="$body"
}

# to_data STATE DATA: LIGGGHTS data file (+ DATA.box with the six bounds)
to_data() { "$PY" "$PEERS" to-data --density "$DENSITY" "$1" "$2" > "$2.box"; }

MAXNP=1; for c in $CORES; do [ "$c" -gt "$MAXNP" ] && MAXNP=$c; done

# ------------------------------------------------------------------ 2. the state file
if [ -z "$STATE" ]; then
  START="$WORKDIR/start_${PARTICLES}_s${SEED}.txt"
  STATE="$WORKDIR/settled_${PARTICLES}_s${SEED}_n${SETTLE_STEPS}.txt"
  if [ "$FORCE" = 1 ] || [ ! -s "$STATE" ]; then
    "$PY" "$PEERS" make-state --particles "$PARTICLES" --seed "$SEED" --height "$HEIGHT" --out "$START"
    if [ "$SETTLE_STEPS" -gt 0 ]; then
      echo "== settling $PARTICLES particles for $SETTLE_STEPS steps ($(awk -v n="$SETTLE_STEPS" -v dt="$DT" 'BEGIN{printf "%.3g", n*dt*1e3}') ms) on $MAXNP core(s), e = $SETTLE_E (temporary)"
      to_data "$START" "$WORKDIR/settle.data"
      write_deck "$WORKDIR/settle.in" "$WORKDIR/settle.data" "$MAXNP" "$SETTLE_E" \
        "compute cn all contact/atom
compute ncsum all reduce sum c_cn
variable vv atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax all reduce max v_vv
variable vrms equal sqrt(2.0*ke/mass(all))
variable zc equal c_ncsum/count(all)
variable vm equal c_vmax
fix report all print $SETTLE_STEPS \"SETTLE vrms \${vrms} vmax \${vm} contacts_per_particle \${zc}\" screen yes" \
        "run $SETTLE_STEPS
dump d all custom 1 settled.dump id x y z radius
dump_modify d sort id
run 0" "$SETTLE_STEPS"
      liggghts_run "$MAXNP" settle.in "$WORKDIR/settle.log"
      SETTLE_LINE=$(grep -m1 '^SETTLE' "$WORKDIR/settle.log" || true)
      echo "   ${SETTLE_LINE:-no SETTLE line} (m/s; contacts counted by LIGGGHTS, walls excluded)"
      "$PY" "$PEERS" dump-to-state "$WORKDIR/settled.dump" "$START" "$STATE" \
        --comment "settle: $SETTLE_STEPS steps of dt $DT s, e $SETTLE_E (temporary), mu $MU; ${SETTLE_LINE:-}"
    else
      cp "$START" "$STATE"
    fi
  else
    echo "== using cached state $STATE (--force to regenerate)"
  fi
fi
[ -s "$STATE" ] || die "state file '$STATE' not found"
echo "== state: $STATE"
echo "   $("$PY" "$PEERS" state-info "$STATE")"
N=$("$PY" "$PEERS" state-info "$STATE" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["particles"])')

# ------------------------------------------------------------------ 3. the race decks
to_data "$STATE" "$WORKDIR/race.data"
for c in $CORES; do
  write_deck "$WORKDIR/race_np$c.in" "$WORKDIR/race.data" "$c" "$REST" "" \
    "run $WARMUP
run $STEPS" "$((WARMUP + STEPS))"
done

# ------------------------------------------------------------------ 4./5. alternate the engines
HAVE_FB=0 FB_ARGS=()
if [ -x "$FLUIDBED" ]; then
  HAVE_FB=1
  FB_HELP=$("$FLUIDBED" --help 2>&1 || true)
  # same skin and warm-up as LIGGGHTS where the driver takes them
  grep -q -- '--skin' <<<"$FB_HELP" && FB_ARGS+=(--skin "$SKIN")
  grep -q -- '--warmup' <<<"$FB_HELP" && FB_ARGS+=(--warmup "$WARMUP")
  echo "== fluidbed: $FLUIDBED --input STATE --steps $STEPS --threads T ${FB_ARGS[*]}"
else
  echo "== fluidbed driver $FLUIDBED not found: LIGGGHTS only (build target bench_dem_throughput to race)"
fi
RESULTS="$WORKDIR/results.txt"
echo "# engine cores particle_steps_per_second  (N=$N steps=$STEPS state=$STATE)" > "$RESULTS"
for r in $(seq 1 "$ROUNDS"); do
  for c in $CORES; do
    if [ "$HAVE_FB" = 1 ]; then
      log="$WORKDIR/fluidbed_r${r}_t$c.log"
      cpu=$(pin_cpu "$r"); pin=(); [ "$c" = 1 ] && [ -n "$cpu" ] && pin=(taskset -c "$cpu")
      OMP_NUM_THREADS=$c "${pin[@]}" "$FLUIDBED" --input "$STATE" --steps "$STEPS" --threads "$c" "${FB_ARGS[@]}" >"$log" 2>&1 \
        || { tail -20 "$log" >&2; die "fluidbed failed (log: $log)"; }
      v=$("$PY" "$PEERS" fluidbed "$log" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_second"])')
      echo "fluidbed $c $v" >> "$RESULTS"
      where=""; [ "$c" = 1 ] && [ -n "$cpu" ] && where=" on CPU $cpu"
      printf '   round %d  fluidbed  %d core(s)%s: %.4g particle-steps/s\n' "$r" "$c" "$where" "$v"
    fi
    log="$WORKDIR/liggghts_r${r}_np$c.log"
    liggghts_run "$c" "race_np$c.in" "$log" "$(pin_cpu "$r")"
    j=$("$PY" "$PEERS" loop "$log")
    v=$(echo "$j" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_second"])')
    t=$(echo "$j" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["loop_seconds"])')
    echo "liggghts $c $v" >> "$RESULTS"
    cpu=$(pin_cpu "$r"); where=""; [ "$c" = 1 ] && [ -n "$cpu" ] && where=" on CPU $cpu"
    printf '   round %d  LIGGGHTS  %d core(s)%s: %.4g particle-steps/s (loop %.3f s, %d steps)\n' "$r" "$c" "$where" "$v" "$t" "$STEPS"
  done
done
[ "$HAVE_FB" = 1 ] || echo "   (fluidbed not run: its columns are empty)"
"$PY" "$PEERS" summary "$RESULTS" --particles "$N" --steps "$STEPS" --state "$STATE" --cpu "${CPU:-unknown}$([ ${#PIN_CPUS[@]} -gt 0 ] && echo "; 1-core runs pinned to CPU(s) ${PIN_CPUS[*]} by round")"
