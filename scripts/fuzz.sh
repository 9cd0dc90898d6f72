#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, Debian's clang: -fsanitize=fuzzer,address,undefined) in
# build-san (cmake/sanitize_address_fuzz.cmake: the folder of the ASan + UBSan tests, so after
# scripts/test_sanitizers.sh address nothing is left to build) and runs each for a bounded
# time, seeded from fuzz/corpus/<target>/ (never written; new inputs go to
# build-san/corpus/<target>/). Prints each target's run count; a crash stops with the input
# saved under build-san/artifacts/ (file it in fuzz/regressions/<target>/).
# Usage: scripts/fuzz.sh [--time S] [TARGET...]
#   --time S   seconds per target (default 30; scripts/test.sh uses the default)
#   TARGET     robot_config sim_config estimator_config gait_config recording dds_sample
#              (default: all)
# A longer run, e.g. 10 minutes each:  scripts/fuzz.sh --time 600
set -euo pipefail
SELF=$(readlink -f "$0")
cd "$(dirname "$0")/.."
ROOT=$PWD
TIME=30
TARGETS=()
while (($#)); do
  case $1 in
    --time) TIME=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$SELF"; exit 0 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
[[ $TIME =~ ^[0-9]+$ && $TIME -ge 1 && $TIME -le 86400 ]] || {
  echo "fuzz: --time $TIME: expected whole seconds in [1, 86400]" >&2; exit 2; }
ALL=(robot_config sim_config estimator_config gait_config recording dds_sample)
((${#TARGETS[@]})) || TARGETS=("${ALL[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL[*]} " == *" $t "* ]] || { echo "fuzz: unknown target '$t' (${ALL[*]})" >&2; exit 2; }
done

DIR=${FUZZ_BUILD_DIR:-build-san}
t0=$(date +%s)
# shellcheck source=sanitizer_build.sh
. scripts/sanitizer_build.sh
sanitizer_configure "$DIR" cmake/sanitize_address_fuzz.cmake
cmake --build "$DIR" -j"$(nproc)" --target "${TARGETS[@]/#/fuzz_}"
echo "fuzz: build $(($(date +%s) - t0)) s"

export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${TARGETS[@]}"; do
  corpus=$DIR/corpus/$t
  mkdir -p "$corpus" "$DIR/artifacts"
  log=$DIR/fuzz_$t.log
  seeds=("$ROOT/fuzz/corpus/$t")
  [ -d "$ROOT/fuzz/regressions/$t" ] && seeds+=("$ROOT/fuzz/regressions/$t")
  if "$DIR/fuzz/fuzz_$t" -max_total_time="$TIME" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$DIR/artifacts/$t-" "$corpus" "${seeds[@]}" \
      >"$log" 2>&1; then
    runs=$(grep -o 'Done [0-9]* runs' "$log" | tail -1 | grep -o '[0-9]*')
    echo "fuzz: $t: ${runs:-?} runs in ${TIME} s, no crash (corpus $(ls "$corpus" | wc -l) inputs)"
  else
    status=1
    echo "fuzz: $t: FAILED, last lines of $log:"
    tail -40 "$log"
    grep -o "Test unit written to .*" "$log" || true
    echo "fuzz: file the input in fuzz/regressions/$t/ (fuzz_regression_tests replays it)"
  fi
done
echo "fuzz: total $(($(date +%s) - t0)) s"
exit $status
