# Sourced by the driver smoke checks: DRIVER SCRATCH from the arguments, a fresh scratch folder,
# the tiny bed's options, and run_tiny (exit code 3 — the tiny bed's standing wave cannot be
# fitted — still writes probes.csv and the checkpoints).
driver=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
tiny=(--particles 1500 --cells-y 30 --ramp-time 0.0005 --fluidize-time 0.002 --record-time 0.001
      --probe-every 5 --threads 1 --quiet)
run_tiny() { "$driver" "${tiny[@]}" "$@" || [ $? -eq 3 ]; }
