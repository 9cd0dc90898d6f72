#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, then runs the co-simulation
# (sim_server + estimator_service over DDS, lockstep) and writes the evaluation report to
# reports/latest/report.md. Default: the trot; pass --scenarios all for the five scenarios.
# Every option goes to scripts/evaluate (see scripts/evaluate --help).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
exec scripts/evaluate --build-dir "${BUILD_DIR:-build}" "$@"
