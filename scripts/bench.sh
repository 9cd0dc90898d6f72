#!/usr/bin/env bash
# Benchmarks (speed targets are measured here, never in timed unit tests):
#   1. records walk, trot, wheel (10 s) and climb_toe (20 s, onto the stairs) with sim_server
#      (offline, seed 1) into
#      $BENCH_DIR (default build/bench_recordings; kept between runs, --fresh redoes them);
#   2. estimator_bench: the synthetic streams (1-4 stance legs, fast and brute-force search)
#      and BM_StepRecording over those recordings (p50/p99 of the 3- and 4-stance samples);
#   3. sim_bench: real-time factor and closure error of the shipped settings on every case,
#      then every solver variant side by side on stand, trot and wheel.
# Run it on a quiet machine; it pins each benchmark to one core (taskset -c 1).
#   scripts/bench.sh [--fresh] [extra estimator_bench flags, e.g. --benchmark_filter=Step]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
BENCH_DIR=${BENCH_DIR:-$BUILD_DIR/bench_recordings}
if [ "${1:-}" = "--fresh" ]; then
  rm -rf "$BENCH_DIR"
  shift
fi
PIN=""
if command -v taskset > /dev/null; then PIN="taskset -c 1"; fi

recordings=()
for gait in walk trot climb_toe wheel; do
  dir="$BENCH_DIR/$gait"
  if [ ! -f "$dir/sensors.csv" ]; then
    duration=10
    if [ "$gait" = climb_toe ]; then duration=20; fi
    echo "bench: recording $gait ($duration s) into $dir"
    "$BUILD_DIR/sim_server/sim_server" --scenario "$gait" --duration "$duration" --seed 1 \
      --mode offline --record "$dir" --log-level warn
  fi
  recordings+=("$(cd "$dir" && pwd)")
done

echo "bench: estimator_bench"
LEGWHEEL_BENCH_RECORDINGS=$(IFS=:; echo "${recordings[*]}") \
  $PIN "$BUILD_DIR/bench/estimator/estimator_bench" "$@"
echo "bench: sim_bench (shipped settings)"
$PIN "$BUILD_DIR/bench/sim/sim_bench"
echo "bench: sim_bench (solver variants side by side)"
$PIN "$BUILD_DIR/bench/sim/sim_bench" --variants all --cases stand,trot,wheel --duration 2
