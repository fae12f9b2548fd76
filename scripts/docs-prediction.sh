#!/usr/bin/env bash
# The measurements of docs/prediction.md, printed as markdown: the graph predictor's scores
# (eval-predictor) and what it is worth to the agent (eval), next to the type-Markov stand-in.
# Usage: scripts/docs-prediction.sh [MP3D_DIR]   (after ./scripts/run.sh: out/buildings, out/episodes)
#   TOPONAV=path/to/toponav (default build/app/toponav); WORK=folder for MP3D imports and weights
#   (default a temporary one); MP3D_WEIGHTS=FILE reuses MP3D-trained weights instead of training.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${TOPONAV:-build/app/toponav}
if [ -n "${WORK:-}" ]; then work=$WORK; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
scores() {  # json label
  python3 - "$1" "$2" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for m, name in (("cggn", "CGGN"), ("type_markov", "type-Markov")):
    s = j[m]
    print(f"| {sys.argv[2]} | {name} | {j['samples']} | {s['node_top1']:.1f} | {s['node_top5']:.1f} | {s['edge_accuracy']:.1f} | {s['edge_recall']:.1f} |")
PY
}
row() {  # label buildings episodes spec [eval args...]
  local label=$1 b=$2 e=$3 s=$4
  shift 4
  $B eval --buildings "$b" --episodes "$e" --agent "$s" --max-steps 15 --seed 0 --quiet --out "$work/r" "$@" >/dev/null
  python3 - "$work/r/metrics.json" "$label" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
acc = m.get("prediction_next_room_accuracy")
print(f"| {sys.argv[2]} | {m['episodes']} | {m['sr']:.1f} | {m['spl']:.1f} | {m['wrong_room_stop_rate']:.1f} | {'-' if acc is None else f'{acc:.1f}'} |")
PY
}
. scripts/paired-row.sh  # after the cd above: the repository root
score_header='| buildings | model | samples | node top-1 | node top-5 | edge accuracy | edge recall |
|---|---|---|---|---|---|---|'
loop_header='| agent | entries | SR | SPL | wrong-room stop (% of failures) | next room imagined right (%) |
|---|---|---|---|---|---|'

echo "### Graph prediction, default test buildings (shipped weights, 3000 samples, seed 0)"
echo
echo "$score_header"
$B eval-predictor --buildings out/buildings/test --samples 3000 --seed 0 --out "$work/gen.json" >/dev/null
scores "$work/gen.json" "18 generated test"
echo
echo "### In the loop, default test episodes (out/episodes/test_area.json)"
echo
echo "$loop_header"
row '`P*,M`' out/buildings/test out/episodes/test_area.json 'P*,M'
row '`G,P*,M` (CGGN)' out/buildings/test out/episodes/test_area.json 'G,P*,M'
row '`G,P*,M` (type-Markov)' out/buildings/test out/episodes/test_area.json 'G,P*,M' --predictor markov
row '`G*,P*,M` (oracle)' out/buildings/test out/episodes/test_area.json 'G*,P*,M'
row '`P,M`' out/buildings/test out/episodes/test_area.json 'P,M'
row '`G,P,M` (CGGN)' out/buildings/test out/episodes/test_area.json 'G,P,M'
row '`G,P,M` (type-Markov)' out/buildings/test out/episodes/test_area.json 'G,P,M' --predictor markov
if [ $# -ge 1 ]; then
  M=$1
  for s in train val; do
    [ -d "$work/mp3d_$s" ] || $B import-mp3d --connectivity "$M/connectivity" --labels "$M/vp2room_label.trainval.json" \
      --scans "$M/scenes_$s.txt" --out "$work/mp3d_$s" >/dev/null 2>&1
  done
  $B train markov --buildings "$work/mp3d_train" --out "$work/markov_mp3d.json" 2>/dev/null
  w=${MP3D_WEIGHTS:-$work/mp3d.tnw}
  [ -f "$w" ] || $B train predictor --buildings "$work/mp3d_train" --val "$work/mp3d_val" --out "$w" --seed 0 --quiet
  $B eval-predictor --buildings "$work/mp3d_val" --weights "$w" --markov "$work/markov_mp3d.json" --samples 3000 --seed 0 \
    --out "$work/mp3d.json" >/dev/null
  echo
  echo "### Graph prediction, MP3D: trained on the 61 train scans, scored on the 11 val scans (3000 samples, seed 0)"
  echo
  echo "$score_header"
  scores "$work/mp3d.json" "11 MP3D val"
  $B episodes --buildings "$work/mp3d_val" --task area --count 300 --seed 0 --out "$work/mp3d_val.json" 2>/dev/null
  echo
  echo "### In the loop, MP3D val layouts (graph-only, 300 Area-Goal episodes, seed 0; G with the MP3D-trained weights)"
  echo
  echo "$loop_header"
  row '`P*,M`' "$work/mp3d_val" "$work/mp3d_val.json" 'P*,M'
  row '`G,P*,M` (CGGN, MP3D train)' "$work/mp3d_val" "$work/mp3d_val.json" 'G,P*,M' --predictor "$w"
  row '`G,P*,M` (type-Markov)' "$work/mp3d_val" "$work/mp3d_val.json" 'G,P*,M' --predictor markov
  row '`G*,P*,M` (oracle)' "$work/mp3d_val" "$work/mp3d_val.json" 'G*,P*,M'
fi

# The same comparisons paired, on sets large enough to tell a few SR points apart: each line is
# `toponav diff A B`'s last line (episodes resampled with their instructions, 2,000 draws).
$B episodes --buildings out/buildings/val --task area --count 1000 --seed 1 --out "$work/val1k.json" >/dev/null 2>&1
echo
echo "### Paired: B − A in SR points with a 95 % interval (toponav diff), default test, 1,000 val and 1,500 MP3D val episodes"
echo
echo "$paired_header"
paired_row 'default test (100)' out/buildings/test out/episodes/test_area.json 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M"
paired_row 'default test (100)' out/buildings/test out/episodes/test_area.json 'P,M' 'G,P,M' "--agent P,M" "--agent G,P,M"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M"
paired_row 'val, seed 1 (1,000), type-Markov G' out/buildings/val "$work/val1k.json" 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M --predictor markov"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'P*,M' 'G*,P*,M' "--agent P*,M" "--agent G*,P*,M"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'P~,M' 'G,P~,M' "--agent P~,M" "--agent G,P~,M"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'P,M' 'G,P,M' "--agent P,M" "--agent G,P,M"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'G,P*,M, G = type-Markov' 'G,P*,M, G = CGGN' "--agent G,P*,M --predictor markov" "--agent G,P*,M --predictor resources/models/predictor.tnw"
paired_row 'val, seed 1 (1,000)' out/buildings/val "$work/val1k.json" 'G,P,M, G = type-Markov' 'G,P,M, G = CGGN' "--agent G,P,M --predictor markov" "--agent G,P,M --predictor resources/models/predictor.tnw"
if [ $# -ge 1 ]; then
  $B episodes --buildings "$work/mp3d_val" --task area --count 1500 --seed 1 --out "$work/mp3d_val1500.json" >/dev/null 2>&1
  paired_row 'MP3D val, seed 1 (1,500), MP3D-trained G' "$work/mp3d_val" "$work/mp3d_val1500.json" 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M --predictor $w"
  paired_row 'MP3D val, seed 1 (1,500), shipped G' "$work/mp3d_val" "$work/mp3d_val1500.json" 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M"
  paired_row 'MP3D val, seed 1 (1,500), type-Markov G' "$work/mp3d_val" "$work/mp3d_val1500.json" 'P*,M' 'G,P*,M' "--agent P*,M" "--agent G,P*,M --predictor markov"
  paired_row 'MP3D val, seed 1 (1,500)' "$work/mp3d_val" "$work/mp3d_val1500.json" 'P*,M' 'G*,P*,M' "--agent P*,M" "--agent G*,P*,M"
  paired_row 'MP3D val, seed 1 (1,500), both G from MP3D train' "$work/mp3d_val" "$work/mp3d_val1500.json" 'G,P*,M, G = type-Markov (MP3D table)' 'G,P*,M, G = CGGN (MP3D)' "--agent G,P*,M --predictor $work/markov_mp3d.json" "--agent G,P*,M --predictor $w"
fi
