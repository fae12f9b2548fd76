#!/usr/bin/env bash
# Regenerates the debugger frames shown in the README (docs/images/debugger_*.png): the main
# job's trace rendered headlessly (`toponav render`), its first and last step.
# Usage: scripts/readme-frames.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}/app/toponav
out=$($B demo --out out)
trace=$(echo "$out" | awk '/^trace/ {print $2}')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$B render --trace "$trace" --out "$tmp/frames" --video "$tmp/episode.mp4"
mkdir -p docs/images
first=$(ls "$tmp/frames" | head -1)
last=$(ls "$tmp/frames" | tail -1)
cp "$tmp/frames/$first" docs/images/debugger_first.png
cp "$tmp/frames/$last" docs/images/debugger_last.png
ls -la docs/images/debugger_*.png
# Two runs side by side (gui --results A --results B, the first outcome flip), under a private
# Xvfb: the random agent against G,P,M on the demo's test episodes.
if command -v Xvfb > /dev/null; then
  eps=out/episodes/test_area.json
  $B eval --buildings out/buildings/test --episodes "$eps" --agent random --out "$tmp/random" > /dev/null
  $B eval --buildings out/buildings/test --episodes "$eps" --agent G,P,M --out "$tmp/gpm" > /dev/null
  Xvfb :97 -screen 0 1280x720x24 +extension GLX -nolisten tcp & xvfb=$!
  sleep 1
  DISPLAY=:97 $B gui --results "$tmp/random" --results "$tmp/gpm" --screenshot docs/images/debugger_compare.png --frames 3
  kill $xvfb
  ls -la docs/images/debugger_compare.png
else
  echo "Xvfb not installed: docs/images/debugger_compare.png not regenerated" >&2
fi
