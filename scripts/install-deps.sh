#!/usr/bin/env bash
# Installs every Debian package toponav needs. Idempotent and non-interactive.
# --sanitizers also installs clang and its runtimes (scripts/test-sanitizers.sh, scripts/fuzz.sh).
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config xauth git
  libeigen3-dev libopencv-dev libassimp-dev libembree-dev libosmesa6-dev libimgui-dev libglfw3-dev libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libcli11-dev libbenchmark-dev
  xvfb ffmpeg libgl1-mesa-dri mesa-utils
  sweethome3d-furniture libmeshoptimizer-dev libzip-dev fonts-dejavu-core jq graphviz
)
if [ "${1:-}" = "--sanitizers" ]; then PKGS+=(clang-14 libclang-rt-14-dev); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
