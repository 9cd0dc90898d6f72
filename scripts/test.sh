#!/usr/bin/env bash
# The README's test command (CI's .ci/run): installs what is missing, builds, checks the
# formatting, runs every test under ctest, then the hardening jobs:
#   1. scripts/test_sanitizers.sh address: clang ASan + UBSan build (build-san), the unit, DDS
#      integration and process tests under it;
#   2. scripts/fuzz.sh: every libFuzzer target (same build-san folder) for LEGWHEEL_FUZZ_TIME
#      seconds each (default 30), its run count in the log;
#   3. LEGWHEEL_TSAN=1 only: scripts/test_sanitizers.sh thread, the TSan build (build-tsan) of
#      the transport and service tests (a separate command: Cyclone DDS, built without TSan,
#      still yields library-internal reports that fail a run now and then: docs/running.md).
# The hardening jobs 1 and 2 run by default (a cold run on this 2-core machine, nothing cached,
# took 32 min: docs/running.md); LEGWHEEL_HARDENING=0 stops after the normal tests, for a
# quick local check.
# Prints each stage's wall time, its CPU time (user + system of every process it ran: on a
# machine shared with other work the wall time grows, the CPU time does not) and the machine's
# load, and a summary line at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
stages=()
cpu_s() { awk '{ print int(($16 + $17) / 100) }' "/proc/$$/stat"; }  # finished children, s
c=$(cpu_s)
stage_done() {  # name, start time
  local wall=$(($(date +%s) - $2)) cpu=$(($(cpu_s) - c))
  stages+=("$1 $wall s")
  echo "test: $1 $wall s wall, $cpu s CPU (load $(cut -d' ' -f1-3 /proc/loadavg))"
  c=$(cpu_s)
}
summary() {
  local s
  s=$(printf '%s, ' "${stages[@]}")
  echo "test: total $(($(date +%s) - t0)) s (${s%, })"
}

t=$(date +%s)
scripts/setup.sh
scripts/check_format.sh
stage_done "normal build" "$t"
t=$(date +%s)
BUILD_DIR=${BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 600 -j2
stage_done "normal tests" "$t"
if [ "${LEGWHEEL_HARDENING:-1}" = 0 ]; then
  summary
  exit 0
fi
t=$(date +%s)
scripts/test_sanitizers.sh address
stage_done "ASan+UBSan build and tests" "$t"
t=$(date +%s)
scripts/fuzz.sh --time "${LEGWHEEL_FUZZ_TIME:-30}"
stage_done "fuzz" "$t"
if [ "${LEGWHEEL_TSAN:-0}" = 1 ]; then
  t=$(date +%s)
  scripts/test_sanitizers.sh thread
  stage_done "TSan build and tests" "$t"
fi
summary
