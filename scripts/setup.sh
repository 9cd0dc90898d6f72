#!/usr/bin/env bash
# Installs the Debian packages the project needs (only the missing ones) and builds it in
# ./build (Release). Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config ccache
  clang-format                               # the format check of scripts/test.sh
  libbullet-dev libbullet-extras-dev         # physics (double precision: the -float64 libraries)
  cyclonedds-dev cyclonedds-tools            # DDS transport (C API, idlc)
  libeigen3-dev libspdlog-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-yaml  # report plots and configs
  tshark                                     # independent RTPS dissector for the wire-name test
  libfastrtps-dev                            # Fast DDS: a second DDS implementation for the interop test
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev  # foxglove_bridge: WebSocket server, JSON
  chromium                                   # headless browser for the replay-page test and picture
)
# node + npm (web/: MCAP export, replay page, Foxglove client tests); any installed node will do.
command -v node > /dev/null || PACKAGES+=(nodejs)
command -v npm > /dev/null || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The npm packages of web/, exactly as pinned in web/package-lock.json (again only when the lock
# file changed). --ignore-scripts: no install step may fetch anything (browsers, binaries).
if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  echo "setup: npm ci in web/"
  (cd web && npm ci --ignore-scripts --no-audit --no-fund)
fi

BUILD_DIR=${BUILD_DIR:-build}
mkdir -p "$BUILD_DIR"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release > "$BUILD_DIR/configure.log" 2>&1 || {
  cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j"$(nproc)"
