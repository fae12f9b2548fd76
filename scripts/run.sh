#!/usr/bin/env bash
# The README's main command: install dependencies, build, run the main job on the embedded
# default world (generates the default buildings into out/ if absent).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
exec ./build/app/toponav demo --out out
