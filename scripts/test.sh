#!/usr/bin/env bash
# Configure, build and run the whole test suite (ctest + GoogleTest). Installs dependencies first.
# Environment: BUILD_DIR (default build), CMAKE_EXTRA (extra cmake arguments).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build="${BUILD_DIR:-build}"
# shellcheck disable=SC2086
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DITMNAV_WERROR=ON -DITMNAV_BUILD_BENCH=ON ${CMAKE_EXTRA:-} > "$build.cmake.log" 2>&1 \
  || { cat "$build.cmake.log"; exit 1; }
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure
