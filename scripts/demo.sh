#!/usr/bin/env bash
# Installs dependencies, builds itmnav and runs the main job: `itmnav demo` on the built-in terrain.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --no-peers
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.cmake.log 2>&1 || { cat build.cmake.log; exit 1; }
cmake --build build -j"$(nproc)" --target itmnav
build/apps/itmnav/itmnav demo --out itmnav-demo "$@"
