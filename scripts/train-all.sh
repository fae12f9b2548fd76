#!/usr/bin/env bash
# Trains every shipped model from nothing, by the exact commands of resources/models/README.md,
# into a fresh folder; times each stage and compares each file with the shipped one (cmp).
# Usage: scripts/train-all.sh            (WORK=/tmp/toponav-train-all: scratch; nothing is deleted)
# Prints one line per stage and the total; writes the same table to $RUN/timing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
T=$(realpath "${TOPONAV:-build/app/toponav}")
W=${WORK:-/tmp/toponav-train-all}
mkdir -p "$W"
RUN=$(mktemp -d "$W/run.XXXXXX")  # a fresh folder each run: empty caches, nothing earlier touched
M=resources/models
rows=()
stage() {  # name, outputs to compare (comma-separated, relative to $RUN), then the command
  local name=$1 outs=$2; shift 2
  local t0 t1 same="" f
  t0=$(date +%s.%N)
  "$@" > "$RUN/$name.log" 2>&1 || { echo "train-all.sh: stage $name failed (log: $RUN/$name.log)" >&2; exit 1; }
  t1=$(date +%s.%N)
  IFS=, read -ra files <<< "$outs"
  for f in "${files[@]}"; do
    [ -n "$f" ] || continue
    if cmp -s "$RUN/$f" "$(basename "$f" | sed 's|^|'"$SHIPPED"'/|')"; then same+="$(basename "$f") identical; "
    else same+="$(basename "$f") DIFFERS; "; fi
  done
  rows+=("$(printf '| %s | %.0f | %s |' "$name" "$(echo "$t1 - $t0" | bc)" "${same:-—}")")
  echo "${rows[-1]}"
}
SHIPPED=$M
load_before=$(cut -d' ' -f1 /proc/loadavg)
start=$(date +%s.%N)
stage gen_train "" "$T" gen --split train --seed 0 --quiet --out "$RUN/train"
stage gen_val "" "$T" gen --split val --seed 0 --quiet --out "$RUN/val"
stage markov "" "$T" train markov --buildings "$RUN/train" --out "$RUN/type_markov.json"
cmp -s "$RUN/type_markov.json" resources/type_markov.json && echo "type_markov.json identical to resources/" \
  || echo "type_markov.json DIFFERS from resources/"
stage room_classifier room_classifier.tnw "$T" train perception --buildings "$RUN/train" --out "$RUN/room_classifier.tnw" \
  --cache "$RUN/cache" --size 128x64 --render-size 128x64 --stem-stride 2 --width 32,64,128,256 --loss focal --epochs 20 --seed 0
stage localizer same_room.tnw,same_room.none.tnw,same_room.raw.tnw "$T" train localizer --buildings "$RUN/train" \
  --out "$RUN/same_room.tnw" --cache "$RUN/cache" --classifier "$RUN/room_classifier.tnw" --seed 0 --variants
stage gen_view_train "" "$T" gen --split train --count 360 --seed 1 --quiet --out "$RUN/view_train"
stage view view.tnw "$T" train view --buildings "$RUN/view_train" --out "$RUN/view.tnw" --cache "$RUN/cache" \
  --classifier "$RUN/room_classifier.tnw" --seed 0 --fine --target cone --temperature 3 --quiet
stage predictor predictor.tnw "$T" train predictor --buildings "$RUN/train" --val "$RUN/val" --out "$RUN/predictor.tnw" --seed 0
stage navigator navigator.tnw "$T" train navigator --buildings "$RUN/train" --agent G,P*,M --count 2000 --epochs 6 --seed 0 \
  --out "$RUN/navigator.tnw"
stage navigator_baseline navigator_baseline.tnw "$T" train navigator --buildings "$RUN/train" --agent P*,M --count 2000 \
  --epochs 6 --seed 0 --out "$RUN/navigator_baseline.tnw"
total=$(echo "$(date +%s.%N) - $start" | bc)
load_after=$(cut -d' ' -f1 /proc/loadavg)
{
  echo "| stage | seconds | same bytes as the shipped file |"
  echo "|---|---:|---|"
  printf '%s\n' "${rows[@]}"
  printf '| **total** | **%.0f** | load average %s before, %s after; %s cores |\n' "$total" "$load_before" "$load_after" "$(nproc)"
} > "$RUN/timing.md"
cat "$RUN/timing.md"
echo "train-all.sh: models in $RUN"
