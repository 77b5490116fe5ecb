#!/usr/bin/env bash
# A sound_wave_bed run that goes unstable stops with a diagnostic instead of writing NaNs:
# a dt 4.6x the set-up limit is refused before any work (exit 2, naming dt and its limit);
# with --unchecked-dt (the experiments' opt-out) the same dt blows the tiny bed apart within
# a few steps, and the run-time guard stops it (exit 4) naming the step, the particle or cell
# and the quantity, and leaves the last state as {gas,particles}_aborted.vtk.
# Usage: scripts/check_run_abort.sh PATH/TO/sound_wave_bed SCRATCH_DIR
set -euo pipefail
source "$(dirname "$0")/tiny_sound_wave_bed.sh"
run_tiny --out "$scratch/settle"
settled=$scratch/settle/settled_state.bin
test -s "$settled"

expect_exit() {  # expect_exit CODE LOG -- command...
  local code=$1 log=$2
  shift 3
  local rc=0
  "$@" 2> "$log" || rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "expected exit $code, got $rc from: $*" >&2
    cat "$log" >&2
    exit 1
  fi
}
expect_exit 2 "$scratch/refused.err" -- "$driver" "${tiny[@]}" --dt 1.5e-6 --restart "$settled" --out "$scratch/refused"
grep -q "invalid parameter 'dt' = 1.5e-06: allowed range is (0, " "$scratch/refused.err"
test ! -e "$scratch/refused/probes.csv"

expect_exit 4 "$scratch/aborted.err" -- "$driver" "${tiny[@]}" --dt 1.5e-6 --unchecked-dt --restart "$settled" --out "$scratch/aborted"
grep -Eq "run aborted at step [0-9]+: (particle id|gas cell) " "$scratch/aborted.err"
test -s "$scratch/aborted/particles_aborted.vtk"
test -s "$scratch/aborted/gas_aborted.vtk"
test ! -e "$scratch/aborted/probes.csv"
echo "run abort: $(grep 'run aborted' "$scratch/aborted.err")"
