#!/usr/bin/env bash
# Builds a chosen set of test executables with AddressSanitizer + UndefinedBehaviorSanitizer
# (FLUIDBED_SANITIZE=ON, Debug with -O1 -g, no -march=native) in build-asan and runs their
# default cases ([long] left out) with ctest; any sanitizer report fails the run.
# The default set covers the code with raw index arithmetic: pair lists (search), transfer
# weights (voidage), the DEM engine and contact history (scene), Adams-Bashforth rings
# (integrate), the gas solver's padded layout and sweeps (fluid), checkpoint/option parsing
# (io), plus the restart and determinism physics tests. Others:
#   FLUIDBED_ASAN_TARGETS="unit_drag unit_analysis" scripts/sanitize.sh
#   FLUIDBED_ASAN_TARGETS=all scripts/sanitize.sh    # every unit_* executable + the default physics
# Usage: scripts/sanitize.sh [jobs]  (default 2). Prints the build and test wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${1:-2}
build=${FLUIDBED_ASAN_DIR:-build-asan}
start=$(date +%s)

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
      -DFLUIDBED_SANITIZE=ON -DFLUIDBED_NATIVE=OFF -DFLUIDBED_BUILD_BENCH=OFF -DFLUIDBED_BUILD_EXAMPLES=OFF >/dev/null

physics="physics_restart_test physics_determinism_test"
default="unit_io unit_integrate unit_search unit_scene unit_voidage unit_fluid $physics"
requested=${FLUIDBED_ASAN_TARGETS:-$default}
if [ "$requested" = "all" ]; then
  requested="$physics"
  for dir in tests/unit/*/; do
    compgen -G "$dir*.cpp" >/dev/null && requested="$requested unit_$(basename "$dir")"
  done
fi
targets=()
for t in $requested; do
  case $t in
    unit_*) [ -d "tests/unit/${t#unit_}" ] && targets+=("$t") ;;
    physics_*) [ -f "tests/physics/${t#physics_}.cpp" ] && targets+=("$t") ;;
  esac
done
echo "sanitize: building ${targets[*]}"
cmake --build "$build" -j"$jobs" --target "${targets[@]}"
built=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# ctest only knows the Catch2 cases of executables that were built (discovery runs after the
# build; the others show as *_NOT_BUILT placeholders); those, the [long] aggregates, the
# package consumer and the example smoke tests are excluded.
(cd "$build" && ctest -LE long -E '_NOT_BUILT|^(package_consumer|example_)' --output-on-failure -j"$jobs" --timeout 900)
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s (wall, $jobs jobs)"
