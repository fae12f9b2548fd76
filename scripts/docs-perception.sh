#!/usr/bin/env bash
# The room classifier end to end (docs/perception.md): default train buildings, the study
# (input size, loss, width) scored on held-out test buildings, the shipped weights
# resources/models/room_classifier.tnw with its loss curve, the evaluation images, the check
# figure the test suite compares against, and the "Room classifier" section of docs/results.md.
# Usage: scripts/docs-perception.sh [--no-study | --sections-only]   (needs jq; real furniture catalogue)
#   --sections-only: rewrite the docs/results.md section from an earlier run's WORK folder
#   WORK=/tmp/toponav-perception  scratch folder (buildings, rendered-set cache, study reports)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${TOPONAV:-build/app/toponav}
W=${WORK:-/tmp/toponav-perception}
STUDY=1 TRAIN=1
case "${1:-}" in
  "") ;;
  --no-study) STUDY=0 ;;
  --sections-only) STUDY=0 TRAIN=0 ;;
  *) echo "docs-perception.sh: unknown argument '$1' (--no-study | --sections-only)" >&2; exit 2 ;;
esac
TEST_SEED=7 TEST_COUNT=12   # test split, a seed never used in training (training: train split, seed 0)
SHIP_ARGS=(--size 128x64 --render-size 128x64 --stem-stride 2 --width 32,64,128,256 --loss focal --epochs 20 --seed 0)
STUDY_EPOCHS=20  # the shipped schedule; the shipped run is the study's size128s2_focal_w32 row
mkdir -p "$W/study"
[ -d "$W/train" ] || $T gen --split train --seed 0 --quiet --out "$W/train"
[ -d "$W/test" ] || $T gen --split test --count $TEST_COUNT --seed $TEST_SEED --quiet --out "$W/test"

if [ $TRAIN = 1 ]; then
# The shipped weights: the whole training — buildings, renders, the room classifier, then the
# same-room classifier on its features (sharing the rendered set) — timed from an empty cache.
mkdir -p resources/models
load_before=$(cut -d' ' -f1 /proc/loadavg)
start=$(date +%s)
S=$(mktemp -d "$W/ship.XXXXXX")  # a fresh folder each run (an empty cache; nothing earlier is deleted)
$T gen --split train --seed 0 --quiet --out "$S/train"
$T train perception --buildings "$S/train" --out resources/models/room_classifier.tnw --cache "$S/cache" \
  --curve docs/images/perception_loss.png --report "$W/ship.json" "${SHIP_ARGS[@]}"
perception_done=$(date +%s)
$T train localizer --buildings "$S/train" --out resources/models/same_room.tnw --cache "$S/cache" \
  --classifier resources/models/room_classifier.tnw --seed 0 --variants
localizer_done=$(date +%s)
# The view model on the feature maps of train buildings the classifier never saw (train split,
# seed 1), so its inputs look like the ones it meets on new buildings (docs/perception.md).
$T gen --split train --count 360 --seed 1 --quiet --out "$S/view_train"
$T train view --buildings "$S/view_train" --out resources/models/view.tnw --cache "$S/cache" \
  --classifier resources/models/room_classifier.tnw --seed 0 --fine --target cone --temperature 3 --quiet
view_s=$(( $(date +%s) - localizer_done ))
total=$(( $(date +%s) - start ))
localizer_s=$(( localizer_done - perception_done ))
load_after=$(cut -d' ' -f1 /proc/loadavg)
printf 'total=%s\nlocalizer_s=%s\nview_s=%s\nload_before=%s\nload_after=%s\n' "$total" "$localizer_s" "$view_s" "$load_before" "$load_after" > "$W/timing.env"
$T eval-perception --buildings "$W/test" --cache "$W/cache" --out "$W/metrics.json"
cp "$W/metrics.per_class.png" docs/images/perception_per_class.png
cp "$W/metrics.confusion.png" docs/images/perception_confusion.png
jq -s '.[0] + {eval: .[1]}' "$W/ship.json" "$W/metrics.json" > "$W/study/size128s2_focal_w32.json"

# The check figures of tests/app/test_perception_cli.cpp and test_localizer_cli.cpp: the first two
# test buildings of the same seed.
C=$(mktemp -d "$W/check.XXXXXX")/buildings
$T gen --split test --count 2 --seed $TEST_SEED --quiet --out "$C"
$T eval-perception --buildings "$C" --out "$W/check.json" --quiet
jq --argjson seed $TEST_SEED '{split: "test", seed: $seed, count: 2, panoramas, top1, class_avg_top1, same_room_accuracy,
  view_top1, view_candidates, tolerance: 3.0, class_avg_tolerance: 6.0,
  note: "written by scripts/docs-perception.sh; tolerances in percentage points (top-1: ~3 of 112 panoramas; class average: one or two panoramas of a small class; same-room: ~7 of 232 pairs; views: ~9 of 294 candidates), for another compiler or Embree ISA"}' \
  "$W/check.json" > resources/models/room_classifier.check.json
$T eval-localizer --buildings "$C" --out "$W/check_localizer.json"
jq --argjson seed $TEST_SEED '{split: "test", seed: $seed, count: 2, pairs, same_room_accuracy, tolerance: 3.0,
  note: "written by scripts/docs-perception.sh: eval-localizer with the shipped same_room.tnw and room_classifier.tnw on gen --split test --count 2 --seed 7 (Debian furniture catalogue); tolerance in percentage points (7 of 232 pairs), for another compiler or Embree ISA"}' \
  "$W/check_localizer.json" > resources/models/same_room.check.json
fi

study() {  # name, then train options; a result of another schedule is redone
  local name=$1; shift
  [ -f "$W/study/$name.json" ] && [ "$(jq .epochs "$W/study/$name.json")" = "$STUDY_EPOCHS" ] && return 0
  $T train perception --buildings "$W/train" --out "$W/study/$name.tnw" --eval-buildings "$W/test" \
    --cache "$W/cache" --report "$W/study/$name.json" --epochs $STUDY_EPOCHS --seed 0 --quiet "$@"
}
if [ $STUDY = 1 ]; then
  # At the shipped schedule: input size, loss, then widths at 128x64 with a stride-2 stem.
  study size64_focal_w16 --size 64x32 --width 16,32,64,128
  study size64_focal_w32 --size 64x32 --width 32,64,128,256
  study size128s2_focal_w16 --size 128x64 --stem-stride 2 --width 16,32,64,128
  study size128s2_ce_w16 --size 128x64 --stem-stride 2 --width 16,32,64,128 --loss ce
  study size128s2_focal_w8 --size 128x64 --stem-stride 2 --width 8,16,32,64
fi

# docs/results.md: replace the section between the markers (or append it).
for f in timing.env ship.json metrics.json; do
  [ -f "$W/$f" ] || { echo "docs-perception.sh: $W/$f missing (run without --sections-only first)" >&2; exit 1; }
done
. "$W/timing.env"
# Every figure the section quotes, read first: a missing one stops the script before the doc changes.
num() { jq -e "$1" "$2"; }
n_classes=$(num '.classes | length' "$W/metrics.json"); classes=$(jq -re .classes "$W/metrics.json")
n_buildings=$(num .buildings "$W/metrics.json"); n_panoramas=$(num .panoramas "$W/metrics.json")
n_excluded=$(jq -e '[.excluded[]] | add // 0' "$W/metrics.json")
top1=$(num '.class_avg_top1*10|round/10' "$W/metrics.json"); top5=$(num '.class_avg_top5*10|round/10' "$W/metrics.json")
top1_all=$(num '.top1*10|round/10' "$W/metrics.json")
render_s=$(num '.render_seconds|round' "$W/ship.json"); train_s=$(num '.train_seconds|round' "$W/ship.json")
ips=$(num '.images_per_second|round' "$W/ship.json")
same_room=$(num '.same_room_accuracy*10|round/10' "$W/metrics.json"); same_pairs=$(num .same_room_pairs "$W/metrics.json")
sec="$W/section.md"
{
  echo "<!-- perception:begin (scripts/docs-perception.sh) -->"
  echo "## Room classifier (docs/perception.md)"
  echo
  echo "Class-averaged over the $n_classes classes kept (\`$classes\`);"
  echo "test: $n_buildings buildings of \`gen --split test --count $TEST_COUNT --seed $TEST_SEED\`, $n_panoramas panoramas"
  echo "($n_excluded labelled viewpoints of the dropped codes not scored). Target: top-1 >= 70, top-5 >= 90."
  echo
  echo "**Shipped** (\`train perception ${SHIP_ARGS[*]}\`): class-averaged top-1 **$top1**,"
  echo "top-5 **$top5**, top-1 over all panoramas $top1_all."
  echo "Whole training, data generation and the same-room classifier included: ${total} s wall on 2 threads"
  echo "(load average ${load_before} before, ${load_after} after; room classifier: render $render_s s,"
  echo "optimisation $train_s s at $ips images/s; \`train localizer --variants\` ${localizer_s} s)."
  echo "Same-room accuracy of the shipped pair on the same test panoramas: $same_room % ($same_pairs pairs)."
  echo
  if ls "$W"/study/*.json >/dev/null 2>&1; then
    echo "**Study** ($STUDY_EPOCHS epochs each, seed 0, same test buildings; times on the shared machine):"
    echo
    echo "| input | stem stride | widths | params | loss | class-avg top-1 | class-avg top-5 | top-1 | train s | images/s |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
    for f in "$W"/study/*.json; do
      jq -r '"| \(.size) | \(.stem_stride) | \(.width) | \(.params) | \(.loss) | \(.eval.class_avg_top1*10|round/10) | \(.eval.class_avg_top5*10|round/10) | \(.eval.top1*10|round/10) | \(.train_seconds|round) | \(.images_per_second|round) |"' "$f"
    done
    echo
  fi
  echo "| class | test panoramas | top-1 | top-5 |"
  echo "|---|---|---|---|"
  jq -r '.per_class | to_entries[] | "| \(.key) \(.value.name) | \(.value.count) | \(if .value.top1 == null then "–" else (.value.top1*10|round/10) end) | \(if .value.top5 == null then "–" else (.value.top5*10|round/10) end) |"' "$W/metrics.json"
  echo
  echo "![loss](images/perception_loss.png)"
  echo "![per class](images/perception_per_class.png)"
  echo "![confusion](images/perception_confusion.png)"
  echo "<!-- perception:end -->"
} > "$sec"
scripts/replace-doc-section.py perception "$sec" docs/results.md
if [ $TRAIN = 1 ]; then
  echo "wrote resources/models/room_classifier.tnw, same_room*.tnw, both check files and docs/results.md (Room classifier)"
else
  echo "wrote docs/results.md (Room classifier) from $W"
fi
