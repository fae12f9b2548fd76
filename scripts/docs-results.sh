#!/usr/bin/env bash
# Regenerates docs/results.md: the paper's agent configurations on the default test episodes
# (and, when MP3D_DIR is given, on the real MP3D layouts, graph-only, with perfect perception),
# plus the instruction parser on real REVERIE instructions (when REVERIE_FILE is given).
# Usage: scripts/docs-results.sh [MP3D_DIR [REVERIE_FILE]]   (run ./scripts/run.sh first)
#   KEEP_ROOMS=1: keep the area-goal-rooms table of the current docs/results.md (26 min to redo)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${TOPONAV:-build/app/toponav}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
work=$tmp
. scripts/paired-row.sh  # after the cd above: the repository root
ablation_pairs() {  # split: the ablation's pairs on 1,000 Area-Goal episodes (seed 1) of out/buildings/SPLIT
  $B episodes --buildings "out/buildings/$1" --task area --count 1000 --seed 1 --out "$tmp/$1_1k.json" >/dev/null 2>&1
  echo "$paired_header"
  for p in baseline:G G:G,P G:G,M G,M:G,P,M baseline:G,P,M G,P,M:G*,P*,M; do
    paired_row "$1 (1,000)" "out/buildings/$1" "$tmp/$1_1k.json" "${p%%:*}" "${p#*:}" "--agent ${p%%:*}" "--agent ${p#*:}"
  done
}
row() {  # spec buildings episodes: one table row from the run's metrics.json (not eval's summary line)
  $B eval --buildings "$2" --episodes "$3" --agent "$1" --max-steps 15 --seed 0 --quiet --out "$tmp/r" >/dev/null
  python3 - "$tmp/r/metrics.json" "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print(f"| `{sys.argv[2]}` | {m['episodes']} | {m['sr']:.1f} | {m['osr']:.1f} | {m['spl']:.1f} | {m['spl_nearest']:.1f} | "
      f"{m['nav_error']:.2f} | {m['wrong_room_stop_rate']:.1f}% |")
PY
}
header='| agent | entries | SR | OSR | SPL | SPL-nearest | nav error (m) | wrong-room stop (% of failures) |
|---|---|---|---|---|---|---|---|'
# The room-classifier section is written by scripts/docs-perception.sh; keep it.
keep=$(sed -n '/<!-- perception:begin/,/<!-- perception:end -->/p' docs/results.md 2>/dev/null || true)
# ... and the same-room / mapping section of scripts/docs-results-mapping.sh.
keep_mapping=$(sed -n '/<!-- mapping:begin/,/<!-- mapping:end -->/p' docs/results.md 2>/dev/null || true)
{
  echo "# Agent results"
  echo
  echo "Written by \`scripts/docs-results.sh\`. Max 15 steps, seed 0. P is the learned perception"
  echo "(room classifier and same-room classifier of resources/models/), \`P~\` the noisy oracle, \`P*\`"
  echo "ground truth; G is the learned graph predictor (CGGN, resources/models/predictor.tnw; docs/prediction.md"
  echo "compares it with the type-Markov stand-in)."
  echo "Numbers are for checking the loop and the rules, not for comparison with the paper."
  echo
  echo "## Area-Goal, default test buildings (out/episodes/test_area.json: 100 episodes, 1–3 instructions each)"
  echo
  echo "$header"
  for s in random baseline G G,P G,M G,P,M G,P~,M G*,P*,M G,P*,M P*,M; do
    row "$s" out/buildings/test out/episodes/test_area.json
  done
  echo
  echo "## Ablation, default test episodes (\`toponav experiment ablation\`, heuristic navigator)"
  echo
  $B experiment ablation --buildings out/buildings/test --episodes out/episodes/test_area.json --seed 0 --quiet \
    --out "$tmp/ablation" >/dev/null
  sed -n '/^| row/,/^$/p' "$tmp/ablation/table.md"  # the table and the blank line after it
  echo "## Ablation, paired, on 1,000 val episodes (B − A in SR points, 95 % interval: \`toponav diff\`)"
  echo
  echo "The 100 default test episodes cannot tell a few SR points apart (intervals of about ±6 to ±11"
  echo "points); the same rows on 1,000 Area-Goal episodes of the 11 default val buildings (seed 1):"
  echo
  ablation_pairs val
  echo
  echo "The same pairs on 1,000 Area-Goal episodes of the 18 default test buildings (seed 1; measured, nothing"
  echo "was chosen on them). Their paths are longer than the 100 default episodes' (9.2 against 7.7"
  echo "viewpoints on average), so every SR is lower:"
  echo
  ablation_pairs test
  echo
  echo "## Object goals, default test buildings (100 episodes, seed 0)"
  echo
  $B episodes --buildings out/buildings/test --task object --count 100 --seed 0 --out "$tmp/object.json" 2>/dev/null
  echo "$header"
  for s in random G,P,M G,P~,M G*,P*,M; do row "$s" out/buildings/test "$tmp/object.json"; done
  echo
  echo "## Ablation, object goals (the same 100 object episodes; \`toponav experiment ablation\`, heuristic navigator)"
  echo
  $B experiment ablation --buildings out/buildings/test --episodes "$tmp/object.json" --seed 0 --quiet \
    --out "$tmp/ablation_object" >/dev/null
  sed -n '/^| row/,/^$/p' "$tmp/ablation_object/table.md" | sed '/^$/d'
  if [ $# -ge 1 ]; then
    echo
    echo "## Area-Goal on the 72 real MP3D layouts (graph-only, perfect perception; 500 episodes, seed 0)"
    echo
    $B import-mp3d --connectivity "$1/connectivity" --labels "$1/vp2room_label.trainval.json" --out "$tmp/mp3d" >/dev/null 2>&1
    $B episodes --buildings "$tmp/mp3d" --task area --count 500 --seed 0 --out "$tmp/mp3d.json" 2>/dev/null
    echo "$header"
    for s in random P* P*,M G*,P* G,P*,M G*,P*,M; do row "$s" "$tmp/mp3d" "$tmp/mp3d.json"; done
    echo
    echo "G here is the shipped CGGN, trained on generated buildings only (docs/prediction.md also has one trained on MP3D train)."
    echo
    echo "## Area-Goal on room graphs, MP3D train -> MP3D val (\`experiment area-goal-rooms\`, 15 room steps, seed 0; docs/navigation.md)"
    echo
    if [ -n "${KEEP_ROOMS:-}" ]; then  # the last run's table (it reads no pixels: the learned perception cannot change it)
      sed -n '/^## Area-Goal on room graphs/,/^## /p' docs/results.md | sed -n '/^| row/,/^$/p' | sed '/^$/d'
    else
      $B import-mp3d --connectivity "$1/connectivity" --labels "$1/vp2room_label.trainval.json" --scans "$1/scenes_train.txt" \
        --out "$tmp/mp3d_train" >/dev/null 2>&1
      $B import-mp3d --connectivity "$1/connectivity" --labels "$1/vp2room_label.trainval.json" --scans "$1/scenes_val.txt" \
        --out "$tmp/mp3d_val" >/dev/null 2>&1
      $B experiment area-goal-rooms --train "$tmp/mp3d_train" --eval "$tmp/mp3d_val" --map-rule --seed 0 --quiet \
        --out "$tmp/area_goal_rooms" >/dev/null
      sed -n '/^| row/,/^$/p' "$tmp/area_goal_rooms/table.md"
    fi
  fi
  if [ $# -ge 2 ]; then
    echo
    echo "## Instruction parser on real REVERIE instructions"
    echo
    echo '```'
    $B episodes --evaluate-parser "$2" --labels "$1/vp2room_label.trainval.json"
    echo '```'
    echo
    echo "The parser's word lists were written while reading errors on half of these scans (23 of"
    echo "46); the two halves score alike (97.0 % and 96.9 %), but the figure is not from held-out text."
  fi
} > "$tmp/results.md"
if [ -n "$keep" ]; then printf '\n%s\n' "$keep" >> "$tmp/results.md"; fi
if [ -n "$keep_mapping" ]; then printf '\n%s\n' "$keep_mapping" >> "$tmp/results.md"; fi
mv "$tmp/results.md" docs/results.md  # only a complete file replaces the old one
echo "wrote docs/results.md"
