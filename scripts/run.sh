#!/usr/bin/env bash
# The README's main job: install dependencies, build, run the default agent on the first default
# test episode (toponav demo), then show it in the debugger: a window when there is a display,
# otherwise the episode rendered headlessly to PNG frames and an MP4 (paths printed).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
B=./build/app/toponav
out=$($B demo --out out)
echo "$out"
trace=$(echo "$out" | awk '/^trace/ {print $2}')
dir=$(dirname "$trace")
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && $B gui --trace "$trace"; then
  exit 0
fi
$B render --trace "$trace" --out "$dir/frames" --video "$dir/episode.mp4"
echo "episode video: $dir/episode.mp4 (frames in $dir/frames)"
