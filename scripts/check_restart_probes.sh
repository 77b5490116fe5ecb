#!/usr/bin/env bash
# Bit-identical restarts of the sound_wave_bed driver on a tiny bed: probes.csv of an
# uninterrupted run equals, byte for byte, that of a run restarted from its fluidized checkpoint
# (no settle, no fluidize) and that of a run restarted from its settled bed (no settle).
# Usage: scripts/check_restart_probes.sh PATH/TO/sound_wave_bed SCRATCH_DIR
set -euo pipefail
source "$(dirname "$0")/tiny_sound_wave_bed.sh"
run_tiny --out "$scratch/straight"
test -s "$scratch/straight/probes.csv"
test -s "$scratch/straight/fluidized_checkpoint.bin"
run_tiny --out "$scratch/from_fluidized" --restart "$scratch/straight/fluidized_checkpoint.bin"
run_tiny --out "$scratch/from_settled" --restart "$scratch/straight/settled_state.bin"
# A restart from the fluidized state must not settle or fluidize again.
test ! -e "$scratch/from_fluidized/settled_state.bin"
test ! -e "$scratch/from_fluidized/fluidized_checkpoint.bin"
cmp "$scratch/straight/probes.csv" "$scratch/from_fluidized/probes.csv"
cmp "$scratch/straight/probes.csv" "$scratch/from_settled/probes.csv"
# A checkpoint that does not match the options (another dt) is refused with its record's name.
if "$driver" "${tiny[@]}" --dt 2e-7 --out "$scratch/mismatch" --restart "$scratch/straight/fluidized_checkpoint.bin" \
     2> "$scratch/mismatch.err"; then
  echo "restart with another dt was accepted" >&2
  exit 1
fi
grep -q "checkpoint dem.dt" "$scratch/mismatch.err"
echo "restart probes: identical ($(wc -l < "$scratch/straight/probes.csv") lines)"
