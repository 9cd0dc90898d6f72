#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
if [ -x scripts/evaluate ] && [ -x "$BUILD_DIR/sim_server/sim_server" ]; then
  exec scripts/evaluate "$@"
fi
exec "$BUILD_DIR/tools/model_info" "$@"
