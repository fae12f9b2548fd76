#!/usr/bin/env bash
# Writes into docs/results.md (between mapping:begin/end markers, replacing an earlier run) the same-room classifier study (three pose variants on the test
# buildings) and the mapping measurement (learned P vs the noisy oracle P~ vs ground truth P*).
# Needs the shipped weights (resources/models/) and the held-out test buildings of the room
# classifier (scripts/docs-perception.sh: test split, seed 7, never used in training):
#   toponav gen --split test --count 12 --seed 7 --out out/buildings/test7
# Usage: scripts/docs-results-mapping.sh [TEST_BUILDINGS [EPISODES_COUNT]]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${TOPONAV:-build/app/toponav}
T=${1:-out/buildings/test7}
N=${2:-40}
M=resources/models
# its runs and cache live beside the build, not in out/ (which is `demo --out out`'s, and holds
# only what the demo writes)
W=${WORK:-build/docs-mapping}
mkdir -p "$W"
sec=$W/section.md
{
  echo "<!-- mapping:begin (written by scripts/docs-results-mapping.sh) -->"
  echo "## Same-room classifier and mapping (issue 6; written by \`scripts/docs-results-mapping.sh\`)"
} > $sec
$B eval-localizer --buildings "$T" --weights $M/same_room.tnw --weights $M/same_room.raw.tnw \
  --weights $M/same_room.none.tnw --cache "$W/cache" --out $W/localizer.json --append-md $sec
$B episodes --buildings "$T" --task area --count "$N" --seed 0 --out $W/episodes.json
runs=()
for spec in "G,P,M" "G,P~,M" "G,P*,M"; do
  d="$W/$(echo "$spec" | tr ',*~' '_SN')"
  rm -rf "$d"
  $B eval --buildings "$T" --episodes $W/episodes.json --agent "$spec" --max-steps 15 --seed 0 --quiet --out "$d"
  runs+=(--results "$d")
done
{
  echo
  echo "### Mapping on test episodes ($N Area-Goal episodes of $T, max 15 steps, seed 0)"
  echo
  echo "Final scene graph of every entry against the building (docs/engine.md, Mapping): room nodes"
  echo "created and true regions among the cameras (means per entry), purity and completeness (% of"
  echo "cameras), fused room-type accuracy (% of room nodes; % of cameras) and each camera's own"
  echo "type accuracy before room fusion (the panorama with the views towards it; docs/engine.md)."
} >> $sec
$B eval-mapping "${runs[@]}" --out $W/mapping.json --append-md $sec
echo "<!-- mapping:end -->" >> $sec
# docs/results.md: replace the section between the markers (or append it).
scripts/replace-doc-section.py mapping "$sec" docs/results.md
echo "wrote docs/results.md (Same-room classifier and mapping)"
