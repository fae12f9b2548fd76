#!/usr/bin/env bash
# Draws docs/images/architecture.png: the CMake target graph of toponav's own targets
# (cmake --graphviz, external libraries left out), rendered with Graphviz's dot.
# Usage: scripts/docs-architecture.sh   (needs graphviz: apt-get install graphviz)
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/build"
cat > "$tmp/build/CMakeGraphVizOptions.cmake" <<'OPT'
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
set(GRAPHVIZ_IGNORE_TARGETS "toponav_tests")
OPT
cmake -S . -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release --graphviz="$tmp/targets.dot" > /dev/null
# Leave out cmake's legend box (a subgraph "clusterLegend").
python3 - "$tmp/targets.dot" > "$tmp/clean.dot" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
print(re.sub(r'subgraph clusterLegend \{.*?\n\}\n', '', s, flags=re.S))
PY
dot -Tpng -Gdpi=110 -Grankdir=BT "$tmp/clean.dot" -o docs/images/architecture.png
echo "wrote docs/images/architecture.png"
