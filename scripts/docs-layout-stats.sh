#!/usr/bin/env bash
# Prints a markdown page: 120 generated train layouts vs the 61 real MP3D train scans. The page
# holds the real scans' counts (MP3D-derived, research terms), so it goes to standard output and
# never into the repository; docs/layout.md quotes only the comparison.
# Usage: scripts/docs-layout-stats.sh [MP3D_DIR] > FILE   (default: toponav stats' own, ../shared/mp3d)
set -euo pipefail
cd "$(dirname "$0")/.."
B=build/app/toponav
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$B gen --split train --count 120 --seed 1000 --quiet --out "$tmp/train"
ref=()
[ $# -ge 1 ] && ref=(--reference "$1")
{
  echo "# Layout statistics: generated vs real"
  echo
  echo "Written by \`scripts/docs-layout-stats.sh\` (120 train layouts, seed 1000; reference: the 61"
  echo "Matterport3D train scans, room graphs by the DESIGN.md rule, counted from the written files)."
  echo
  echo '```'
  $B stats --buildings "$tmp/train" "${ref[@]}" 2>/dev/null
  echo '```'
  echo
  echo "Sets of 20 buildings (seeds 1–8 of the val split):"
  echo
  echo '```'
  for s in 1 2 3 4 5 6 7 8; do
    $B gen --split val --count 20 --seed $s --quiet --out "$tmp/v$s"
    printf 'seed %s  ' $s
    $B stats --buildings "$tmp/v$s" "${ref[@]}" 2>/dev/null | grep "total variation"
  done
  echo '```'
}
