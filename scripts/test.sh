#!/usr/bin/env bash
# Builds fluidbed's tests with g++ (Release) and runs the default suite (everything but
# the [long] validation runs), then checks that the unit tests also compile with clang++ (at -O0: a compile check;
# FLUIDBED_CLANG_ALL=1 compiles the physics tests too).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest -LE long --output-on-failure -j"$jobs")
if [ "${FLUIDBED_SKIP_CLANG:-0}" != "1" ]; then
  # A compile check only (the g++ build above runs the suite): -O0 and no header check, to
  # keep CI's build time down.
  cmake -S . -B build-clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
        -DFLUIDBED_BUILD_BENCH=OFF -DFLUIDBED_BUILD_EXAMPLES=OFF -DFLUIDBED_HEADER_CHECK=OFF >/dev/null
  # The unit executables cover every policy family; FLUIDBED_CLANG_ALL=1 also builds the
  # physics tests (about 4 more minutes on 2 cores).
  targets=()
  if [ "${FLUIDBED_CLANG_ALL:-0}" != "1" ]; then
    for dir in tests/unit/*/; do targets+=(--target "unit_$(basename "$dir")"); done
  fi
  cmake --build build-clang -j"$jobs" "${targets[@]}"
  echo "fluidbed: the unit tests${FLUIDBED_CLANG_ALL:+ and physics tests} also compile with clang++"
fi
