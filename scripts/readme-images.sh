#!/usr/bin/env bash
# Regenerates the README pictures in docs/images/ from the main job's output.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(build/app/toponav demo --out out)
echo "$out"
dir=$(echo "$out" | awk '/^map/ {print $2}' | xargs dirname)
mkdir -p docs/images
cp "$dir/map.png" docs/images/map.png
for t in kitchen bedroom bathroom living_room; do
  [ -f "$dir/pano_$t.png" ] && cp "$dir/pano_$t.png" docs/images/
done
ls -la docs/images
