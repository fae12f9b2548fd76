#!/usr/bin/env bash
# Fails when a tracked file holds data of Matterport3D or REVERIE (research terms: read in place
# from ../shared, never copied into the repository): any of the real scan ids or viewpoint ids,
# or a REVERIE instruction. Skipped, saying so, when the real data is not beside the checkout.
#   scripts/check-no-mp3d-data.sh [MP3D_DIR] [REVERIE_DIR]     (default ../shared/mp3d, ../shared/reverie)
set -euo pipefail
cd "$(dirname "$0")/.."
mp3d=${1:-../shared/mp3d}
reverie=${2:-../shared/reverie}
if [ ! -d "$mp3d/connectivity" ]; then
  echo "check-no-mp3d-data: no $mp3d/connectivity here; skipped"
  exit 0
fi
ids=$(mktemp)
trap 'rm -f "$ids"' EXIT
cat "$mp3d"/scenes_*.txt 2>/dev/null | tr -d '\r' | grep -v '^$' >"$ids" || true
grep -oh '"image_id": *"[0-9a-f]\{32\}"' "$mp3d"/connectivity/*_connectivity.json | grep -o '[0-9a-f]\{32\}' >>"$ids"
if [ -d "$reverie" ] && command -v python3 >/dev/null; then
  python3 - "$reverie" >>"$ids" <<'PY'
import glob, json, sys
for f in glob.glob(sys.argv[1] + "/**/*.json", recursive=True):
    try:
        items = json.load(open(f))
    except (OSError, ValueError):
        continue
    for e in items if isinstance(items, list) else []:
        for t in e.get("instructions", []) if isinstance(e, dict) else []:
            if len(t.strip()) > 25:
                print(t.strip())
PY
fi
found=$(git ls-files -z | xargs -0 grep -l -F -f "$ids" -- 2>/dev/null || true)
if [ -n "$found" ]; then
  echo "check-no-mp3d-data: tracked files hold Matterport3D or REVERIE data (read it from $mp3d, never copy it):" >&2
  echo "$found" >&2
  exit 1
fi
echo "check-no-mp3d-data: $(wc -l <"$ids") real ids and instructions, none in the $(git ls-files | wc -l) tracked files"
