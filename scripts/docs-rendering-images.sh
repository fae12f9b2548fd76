#!/usr/bin/env bash
# Regenerates the pictures of docs/rendering.md: one lit 1024×512 panorama per room type of the
# first three default test buildings of seed 1 (the viewpoint nearest its room's centre), plus
# the depth and region ids of the kitchen view.
# Usage: scripts/docs-rendering-images.sh [TYPES]   (default: "k b a l o d f v n"; needs jq)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${TOPONAV:-build/app/toponav}
types=${1:-"k b a l o d f v n"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$B gen --split test --count 3 --seed 1 --quiet --out "$tmp/b"
mkdir -p docs/images
for t in $types; do
  best=""
  for dir in "$tmp"/b/*/; do
    id=$(basename "$dir")
    # Viewpoints of type $t with the squared distance to their region's box centre.
    jq -r --arg t "$t" --arg id "$id" --slurpfile bj "$dir/building.json" '
      ($bj[0].regions | map({key: (.index|tostring), value: .}) | from_entries) as $R
      | .pano_info[$id] | to_entries[] | select(.value.region_label == $t)
      | $R[.value.region_index] as $r
      | ((.value.position[0]|tonumber) - ($r.min[0] + $r.max[0]) / 2) as $dx
      | ((.value.position[1]|tonumber) - ($r.min[1] + $r.max[1]) / 2) as $dy
      | "\($dx * $dx + $dy * $dy) \($id) \(.key)"' "$dir/vp2room_label.json"
  done | sort -g | head -1 > "$tmp/pick"
  read -r _ id vp < "$tmp/pick" || { echo "no room of type $t"; continue; }
  $B pano "$tmp/b/$id" --viewpoint "$vp" --size 1024x512 --out "docs/images/rendering_$t.png"
  echo "$t: $id $vp -> docs/images/rendering_$t.png"
  if [ "$t" = k ]; then
    $B pano "$tmp/b/$id" --viewpoint "$vp" --size 512x256 --kind depth --out docs/images/rendering_k_depth.png
    $B pano "$tmp/b/$id" --viewpoint "$vp" --size 512x256 --kind region --out docs/images/rendering_k_region.png
  fi
done
