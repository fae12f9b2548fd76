#!/usr/bin/env bash
# Writes docs/furniture.md: which Sweet Home 3D catalogue models draw each furniture class of
# resources/furniture_classes.json, with their authors and licences (the attribution the CC-BY
# models ask for). Reads the furniture cache's index (built from Debian's sweethome3d-furniture).
# Usage: scripts/docs-furniture.sh     (needs jq)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${TOPONAV:-build/app/toponav}
msg=$($T furniture-cache 2>&1) || { echo "docs-furniture: $msg" >&2; exit 1; }
dir=$(echo "$msg" | sed -n 's/.* in \(\/.*\)$/\1/p' | tail -1)
[ -f "$dir/index.json" ] || { echo "docs-furniture: no furniture cache index in '$msg'" >&2; exit 1; }
out=docs/furniture.md
tmp=$(mktemp)
{
  echo "# Furniture: classes, models and their authors"
  echo
  echo "Written by \`scripts/docs-furniture.sh\` from \`resources/furniture_classes.json\` and the"
  echo "furniture cache built from Debian's \`sweethome3d-furniture\` package (read at run time from"
  echo "\`/usr/share/sweethome3d/furniture\`; no model is stored in this repository). Models under"
  echo "CC-BY are used under its terms: their authors are listed here, and every picture in these docs"
  echo "that shows furniture shows models from this table."
  echo
  echo "## Room programs"
  echo
  echo "| room | required | optional (p = 0.6 each) | must end up with (one of each group) |"
  echo "|---|---|---|---|"
  jq -r '.rooms | to_entries[] | "| \(.key) | \(.value.required | join(", ")) | \(.value.optional | join(", ")) | \((.value.minimum // (.value.required | map([.]))) | map(join(" or ")) | join("; ")) |"' resources/furniture_classes.json
  echo
  echo "## Models"
  echo
  echo "| class | catalogue id | name | author | licence |"
  echo "|---|---|---|---|---|"
  jq -r --slurpfile idx "$dir/index.json" '
    ($idx[0].models | map({key: .id, value: .}) | from_entries) as $M
    | .classes | to_entries[] | .key as $cls
    | [.value.models[], (.value.fallback // [])[]] | flatten | unique[]
    | select($M[.] != null) | $M[.] as $m
    | "| \($cls) | \(.) | \($m.name) | \($m.creator) | \($m.license) |"' resources/furniture_classes.json
} > "$tmp"
chmod 644 "$tmp"
mv "$tmp" "$out"
echo "wrote $out"
