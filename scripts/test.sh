#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, checks the formatting, runs every
# test under ctest. LEGWHEEL_HARDENING=1 adds the ASan + UBSan job (scripts/test_sanitizers.sh
# address) and a short run of every fuzz target (scripts/fuzz.sh, LEGWHEEL_FUZZ_TIME s each,
# default 30); LEGWHEEL_TSAN=1 with it adds the TSan job. The hardening jobs are not in the
# default run yet: they have not been measured green within CI's time on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
scripts/setup.sh
scripts/check_format.sh
BUILD_DIR=${BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 600 -j2
echo "test: normal build and tests $(($(date +%s) - t0)) s"
if [ "${LEGWHEEL_HARDENING:-0}" != 1 ]; then exit 0; fi
t1=$(date +%s)
if [ "${LEGWHEEL_TSAN:-0}" = 1 ]; then
  scripts/test_sanitizers.sh address thread
else
  scripts/test_sanitizers.sh address
fi
echo "test: sanitizers $(($(date +%s) - t1)) s"
t2=$(date +%s)
scripts/fuzz.sh --time "${LEGWHEEL_FUZZ_TIME:-30}"
echo "test: fuzz $(($(date +%s) - t2)) s; total $(($(date +%s) - t0)) s"
