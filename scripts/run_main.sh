#!/usr/bin/env bash
# Builds fluidbed's main driver and runs the sound-wave bed at its small default (the `quick`
# case: case 1 height and physics in a column one cell wide with periodic sides, ~5 minutes on 2
# cores). Extra arguments go to
# the driver (see: build/examples/sound_wave_bed --help), e.g. `--case 1`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target sound_wave_bed
./build/examples/sound_wave_bed --out sound_wave_out "$@"
echo "fluidbed: summary in sound_wave_out/summary.json, plots in sound_wave_out/*.png"
