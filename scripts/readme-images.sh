#!/usr/bin/env bash
# Regenerates the README pictures in docs/images/: the main job's map, and one lit panorama per
# room type (scripts/docs-rendering-images.sh, also used by docs/rendering.md).
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(build/app/toponav demo --out out)
echo "$out"
dir=$(echo "$out" | awk '/^map/ {print $2}' | xargs dirname)
mkdir -p docs/images
cp "$dir/map.png" docs/images/map.png
scripts/docs-rendering-images.sh
