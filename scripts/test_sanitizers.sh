#!/usr/bin/env bash
# The sanitizer jobs, each in its own folder (scripts/test.sh runs address after the normal
# tests; thread with LEGWHEEL_TSAN=1):
#   address: ASan + UBSan (-fsanitize=address,undefined -fno-sanitize-recover=undefined), clang
#            -O1, build-san (cmake/sanitize_address_fuzz.cmake; the same folder holds the
#            libFuzzer targets of scripts/fuzz.sh). Runs every unit test, the DDS integration
#            tests (dds_service_test, sim_server_dds_test, dds_fastdds_interop,
#            dds_wire_names_tshark: real processes, real Cyclone DDS on loopback) and the
#            process tests (cli_checks_test, recording_survival_test).
#   thread:  TSan, clang -O1, build-tsan (cmake/sanitize_thread.cmake): the transport and
#            service tests (transport_tests, transport_alloc_tests, dds_service_test: listener
#            threads, the estimate queue); only their targets are built (no Bullet).
# Not under a sanitizer (normal build only): the scripted end-to-end tests (python / node:
# evaluate_short_trot, robustness_tiny_matrix, netns_*, web_*, install_uses_installed_data,
# wheel_replay_*, config_docs_up_to_date) and the tests with a wall-clock budget (TIMED_TESTS).
# Usage: scripts/test_sanitizers.sh [address] [thread]   (default: both)
# Suppressions (library findings only, each commented): tests/sanitizers/.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
# shellcheck source=sanitizer_build.sh
. scripts/sanitizer_build.sh
JOBS=${JOBS:-$(nproc)}
SUPP=$ROOT/tests/sanitizers
WHICH=("$@")
((${#WHICH[@]})) || WHICH=(address thread)

elapsed() { echo "$(($(date +%s) - $1)) s"; }

# Tests with a wall-clock budget (the sanitizers' 2-5x slowdown breaks the budget, not the code;
# they run in the normal build): no realtime tick blocked > 1 ms;
# a 16 MB config read in < 60 s (70 s under ASan on this loaded machine, 12 s of it CPU); realtime
# runs that must keep the 1 kHz wall clock without a dropped sample (under ASan on the loaded
# machine the loop fell 0.47 s behind, the estimator 21 samples).
TIMED_TESTS='ConfigReader.SixteenMegabyteConfigLoadsWithinSixtySeconds|SimLoopTest.RealtimeKeepsTheWallClockAndNeverWaits|DegradationTest.StartHandshakeLosesNoSampleWhenTheEstimatorComesLate|ServiceTest.EstimatorKilledAndRestartedDuringRealtimeRun|SimServerDdsTest.RealtimeSurvivesEstimatorRestartWithoutBlocking'
# The scripted end-to-end tests, normal build only (see above).
SCRIPTED_TESTS='^evaluate_short_trot$|^robustness_tiny_matrix$|^netns_|^web_|^install_uses_installed_data$|^wheel_replay_|^config_docs_up_to_date$'

run_address() {
  local dir=${ASAN_BUILD_DIR:-build-san} t0 t1
  t0=$(date +%s)
  sanitizer_configure "$dir" cmake/sanitize_address_fuzz.cmake
  cmake --build "$dir" -j"$JOBS"
  echo "test_sanitizers: ASan+UBSan build $(elapsed "$t0")"
  export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$SUPP/ubsan.supp
  export LSAN_OPTIONS=suppressions=$SUPP/lsan.supp:print_suppressions=0
  t1=$(date +%s)
  # Everything chosen but the Fast DDS interop test, which runs below with one ASan check off.
  ctest --test-dir "$dir" --output-on-failure --timeout 900 -j2 \
    -E "^dds_fastdds_interop\$|$TIMED_TESTS|$SCRIPTED_TESTS"
  # libfastrtps 2.9 (Debian, not ours): RTPSReader::~RTPSReader deletes through a base pointer
  # of another size (new-delete-type-mismatch) when the Fast DDS subscriber shuts down. ASan
  # cannot suppress that check by file, so it is switched off for this one test only.
  ASAN_OPTIONS=$ASAN_OPTIONS:new_delete_type_mismatch=0 \
    ctest --test-dir "$dir" --output-on-failure --timeout 300 -R '^dds_fastdds_interop$'
  echo "test_sanitizers: ASan+UBSan tests $(elapsed "$t1") (total $(elapsed "$t0"))"
}

run_thread() {
  local dir=${TSAN_BUILD_DIR:-build-tsan} t0 t1
  t0=$(date +%s)
  sanitizer_configure "$dir" cmake/sanitize_thread.cmake
  cmake --build "$dir" -j"$JOBS" --target transport_tests transport_alloc_tests \
    dds_service_test estimator_service
  echo "test_sanitizers: TSan build $(elapsed "$t0")"
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$SUPP/tsan.supp
  t1=$(date +%s)
  # The DDS-labelled tests of the built executables (the wire and interop scripts need more).
  ctest --test-dir "$dir" --output-on-failure --timeout 900 -j2 -L dds \
    -E "NOT_BUILT|^dds_wire_names_tshark\$|^dds_fastdds_interop\$|$TIMED_TESTS|$SCRIPTED_TESTS"
  echo "test_sanitizers: TSan tests $(elapsed "$t1") (total $(elapsed "$t0"))"
}

for w in "${WHICH[@]}"; do
  case $w in
    address) run_address ;;
    thread) run_thread ;;
    *) echo "test_sanitizers: unknown sanitizer '$w' (address or thread)" >&2; exit 2 ;;
  esac
done
