#!/usr/bin/env bash
# Byte-for-byte reproduction check for refactors that must not change a result.
#   scripts/check-reproduce.sh run DIR [BINARY]   # writes every output below into DIR
#   scripts/check-reproduce.sh compare A B        # cmp of every file; exit 1 on any difference
# Run `run` with the old build and the new build (same out/ sets: ./scripts/run.sh makes them),
# then `compare`. MP3D_DIR (default ../shared/mp3d) adds the real graph-only layouts when present.
# What it covers: gen (2 test buildings), the type-Markov table, eval on the default Area-Goal
# test episodes for every slot kind (learned P, P~, P*, G, G*, M, random), object goals, real
# MP3D layouts, eval-perception, eval-mapping, and a few traces (all traces are compared).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: check-reproduce.sh run DIR [BINARY] | compare A B}
if [ "$mode" = compare ]; then
  a=${2:?A}; b=${3:?B}
  status=0
  n=0
  while IFS= read -r -d '' f; do
    rel=${f#"$a"/}
    n=$((n + 1))
    if [ ! -f "$b/$rel" ]; then echo "missing in $b: $rel"; status=1; continue; fi
    cmp -s "$f" "$b/$rel" || { echo "differs: $rel"; status=1; }
  done < <(find "$a" -type f ! -name '*.log' -print0 | sort -z)
  while IFS= read -r -d '' f; do
    rel=${f#"$b"/}
    [ -f "$a/$rel" ] || { echo "missing in $a: $rel"; status=1; }
  done < <(find "$b" -type f ! -name '*.log' -print0 | sort -z)
  [ $status = 0 ] && echo "identical: $n files"
  exit $status
fi
[ "$mode" = run ] || { echo "unknown mode $mode" >&2; exit 2; }
D=${2:?DIR}
B=$(realpath "${3:-build/app/toponav}")
MP3D=${MP3D_DIR:-../shared/mp3d}
mkdir -p "$D"
D=$(cd "$D" && pwd)
log() { echo "== $*" >&2; }
log gen
$B gen --split test --count 2 --seed 0 --quiet --out "$D/gen" > /dev/null
log type-markov
$B train markov --buildings out/buildings/train --out "$D/type_markov.json" > /dev/null
E=out/episodes/test_area.json
for s in random baseline G,P,M 'G,P~,M' 'G*,P*,M' 'G,P*,M' 'P*,M'; do
  log "eval $s"
  d="$D/area/$(echo "$s" | tr ',*~' '_SN')"
  $B eval --buildings out/buildings/test --episodes $E --agent "$s" --max-steps 15 --seed 0 --quiet --out "$d" \
    > "$D/area_$(echo "$s" | tr ',*~' '_SN').stdout"
done
log "object episodes"
$B episodes --buildings out/buildings/test --task object --count 100 --seed 0 --out "$D/object.json" 2> /dev/null
for s in G,P,M 'G*,P*,M'; do
  log "eval object $s"
  $B eval --buildings out/buildings/test --episodes "$D/object.json" --agent "$s" --max-steps 15 --seed 0 --quiet \
    --out "$D/object/$(echo "$s" | tr ',*~' '_SN')" > /dev/null
done
if [ -d "$MP3D/connectivity" ]; then
  log "mp3d"
  # traces record the buildings root: the same path in every run, so two runs compare byte for byte
  tmp=${TMPDIR:-/tmp}/toponav-check-reproduce
  rm -rf "$tmp"
  mkdir -p "$tmp"
  trap 'rm -rf "$tmp"' EXIT
  $B import-mp3d --connectivity "$MP3D/connectivity" --labels "$MP3D/vp2room_label.trainval.json" --out "$tmp/mp3d" > /dev/null 2>&1
  $B episodes --buildings "$tmp/mp3d" --task area --count 500 --seed 0 --out "$D/mp3d.json" 2> /dev/null
  for s in 'G,P*,M' 'G*,P*,M'; do
    $B eval --buildings "$tmp/mp3d" --episodes "$D/mp3d.json" --agent "$s" --max-steps 15 --seed 0 --quiet \
      --out "$D/mp3d/$(echo "$s" | tr ',*~' '_SN')" > /dev/null
  done
fi
log eval-perception
$B eval-perception --buildings out/buildings/test --out "$D/perception.json" > /dev/null
log eval-mapping
(cd "$D" && $B eval-mapping --results area/G_P_M --results area/G_PN_M --out mapping.json > /dev/null)  # paths are recorded
log done
