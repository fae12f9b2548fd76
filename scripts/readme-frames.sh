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
