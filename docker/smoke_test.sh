#!/usr/bin/env bash
# End-to-end check of the container deliverable, from a fresh Debian bookworm machine:
#   1. installs docker.io / docker-compose / debootstrap if missing (apt-get), starts dockerd
#      if no engine answers;
#   2. builds the base images (docker/make_base_image.sh) if missing, then the image
#      legwheel:latest (docker/Dockerfile);
#   3. runs docker/compose.yaml: sim_server and estimator_service in two containers, a short
#      lockstep co-simulation over DDS;
#   4. checks that every sample was answered (summary.json, estimates.csv, the service's
#      counters, no error lines) and that the DDS estimates equal an offline replay of the
#      same recording (estimator_replay in the image; only the timing column may differ);
#   5. removes its containers and network (always), and the recording unless KEEP=1.
# Exits non-zero with a message saying what failed. Not part of scripts/test.sh (minutes).
#
#   sudo docker/smoke_test.sh
#   sudo SCENARIO=walk DURATION=10 KEEP=1 docker/smoke_test.sh
#
# Environment: SCENARIO (trot), DURATION (5 simulated s), NICE (19: niceness of everything
# heavy, including a dockerd this script starts; a running engine keeps its own), KEEP (0),
# REBUILD_BASE (0: build the base images only when missing).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SCENARIO=${SCENARIO:-trot}
DURATION=${DURATION:-5}
NICE=${NICE:-19}
KEEP=${KEEP:-0}
REBUILD_BASE=${REBUILD_BASE:-0}
IMAGE=legwheel:latest
PROJECT=lwsmoke$$

say() { echo "[smoke_test] $*"; }
fail() { echo "[smoke_test] FAIL: $*" >&2; exit 1; }
now() { date +%s; }
n() { nice -n "$NICE" "$@"; }

[ "$(id -u)" -eq 0 ] || fail "run as root (apt-get, dockerd, debootstrap)"
t_start=$(now)

# --- 1. engine and tools ------------------------------------------------------------------
need=()
command -v dockerd >/dev/null || need+=(docker.io)
command -v debootstrap >/dev/null || need+=(debootstrap)
if ! docker compose version >/dev/null 2>&1 && ! command -v docker-compose >/dev/null; then
  need+=(docker-compose)
fi
if ((${#need[@]})); then
  say "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  n apt-get update -q >/dev/null
  n apt-get install -y -q "${need[@]}" >/dev/null || fail "apt-get install ${need[*]} failed"
fi

start_dockerd() {  # $@: extra dockerd flags; returns 0 once `docker info` answers
  local log=/var/log/legwheel-dockerd.log
  say "starting dockerd $* (log $log)"
  nohup nice -n "$NICE" dockerd "$@" >"$log" 2>&1 &
  local pid=$!
  for _ in $(seq 60); do
    docker info >/dev/null 2>&1 && return 0
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.5
  done
  kill "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  say "dockerd $* did not come up; last lines of $log:"
  tail -5 "$log" >&2
  return 1
}
if ! docker info >/dev/null 2>&1; then
  start_dockerd || start_dockerd --iptables=false || start_dockerd --iptables=false --storage-driver=vfs \
    || fail "no docker engine: dockerd would not start (see /var/log/legwheel-dockerd.log)"
fi
say "engine: docker $(docker version --format '{{.Server.Version}}' 2>/dev/null)"

if docker compose version >/dev/null 2>&1; then
  COMPOSE=(docker compose)
else
  COMPOSE=(docker-compose)
fi
COMPOSE+=(-p "$PROJECT" -f "$ROOT/docker/compose.yaml")

# --- 2. images ----------------------------------------------------------------------------
t0=$(now)
if [ "$REBUILD_BASE" = 1 ] || ! docker image inspect legwheel/bookworm-build:latest \
     legwheel/bookworm-run:latest >/dev/null 2>&1; then
  say "building the base images (debootstrap)"
  n "$ROOT/docker/make_base_image.sh" > /tmp/legwheel-base-image.log 2>&1 \
    || { tail -20 /tmp/legwheel-base-image.log >&2; fail "make_base_image.sh failed (log /tmp/legwheel-base-image.log)"; }
fi
t_base=$(( $(now) - t0 ))
t0=$(now)
say "building $IMAGE"
n docker build -q -f "$ROOT/docker/Dockerfile" -t "$IMAGE" "$ROOT" > /tmp/legwheel-image-build.log 2>&1 \
  || { tail -30 /tmp/legwheel-image-build.log >&2; fail "docker build failed (log /tmp/legwheel-image-build.log)"; }
t_build=$(( $(now) - t0 ))

# --- 3. co-simulation ---------------------------------------------------------------------
runs=$(mktemp -d /tmp/legwheel-smoke.XXXXXX)
cleanup() {
  "${COMPOSE[@]}" down --remove-orphans >/dev/null 2>&1 || true
  if [ "$KEEP" = 1 ]; then say "recording kept in $runs"; else rm -rf "$runs"; fi
}
trap cleanup EXIT
export LEGWHEEL_SCENARIO=$SCENARIO LEGWHEEL_DURATION=$DURATION LEGWHEEL_RUNS=$runs
log=$runs/compose.log
say "co-simulation: $SCENARIO, $DURATION s simulated, lockstep, two containers"
t0=$(now)
set +e
n timeout 900 "${COMPOSE[@]}" up --no-color --abort-on-container-exit --exit-code-from sim-server \
  > "$log" 2>&1
rc=$?
set -e
t_run=$(( $(now) - t0 ))
"${COMPOSE[@]}" logs --no-color estimator > "$runs/estimator.log" 2>&1 || true
if [ "$rc" -ne 0 ]; then
  tail -30 "$log" >&2
  fail "co-simulation failed (sim-server exit code $rc); log above"
fi

# --- 4. checks ----------------------------------------------------------------------------
dir=$runs/$SCENARIO
summary=$dir/summary.json
[ -s "$summary" ] || fail "no $summary written by sim_server"
field() {  # the integer after "name": in summary.json
  grep -o "\"$1\": [0-9]*" "$summary" | head -1 | grep -o '[0-9]*$' || echo missing
}
samples=$(field samples)
published=$(field samples_published)
received=$(field estimates_received)
expected=$(awk -v d="$DURATION" 'BEGIN { printf "%d", d * 1000 + 0.5 }')
for k in publish_failures estimates_bad_input estimates_foreign estimates_unmatched estimates_dropped; do
  v=$(field "$k")
  [ "$v" = 0 ] || fail "summary.json: $k = $v (expected 0)"
done
[ "$samples" = "$expected" ] || fail "sim_server simulated $samples samples, expected $expected"
[ "$published" = "$samples" ] || fail "$published samples published over DDS for $samples simulated"
[ "$received" = "$samples" ] || fail "$received estimates came back for $samples samples"
rows() { echo $(( $(wc -l < "$1") - 1 )); }
[ "$(rows "$dir/estimates.csv")" = "$samples" ] || fail "estimates.csv has $(rows "$dir/estimates.csv") rows, expected $samples"
[ "$(rows "$dir/sensors.csv")" = "$samples" ] || fail "sensors.csv has $(rows "$dir/sensors.csv") rows, expected $samples"
service_line=$(grep "shutting down:" "$runs/estimator.log" || true)
[ -n "$service_line" ] || fail "estimator_service printed no counters on shutdown (see $runs/estimator.log)"
echo "$service_line" | grep -q "accepted $samples, rejected 0," || fail "estimator_service: $service_line"
echo "$service_line" | grep -q "estimates published $samples, publish failures 0" || fail "estimator_service: $service_line"
if grep -E "\] \[(error|critical)\]" "$log" "$runs/estimator.log"; then
  fail "error lines in the logs (above)"
fi

# The DDS estimates equal an offline replay of the same recording, but for compute_time_us.
n docker run --rm -v "$runs:/runs" "$IMAGE" estimator_replay "/runs/$SCENARIO" --prefix replay_ \
  --settle 1 --json "/runs/$SCENARIO/replay_metrics.json" > "$runs/replay.log" 2>&1 \
  || { cat "$runs/replay.log" >&2; fail "estimator_replay failed in the container"; }
col=$(head -1 "$dir/estimates.csv" | tr , '\n' | grep -n '^compute_time_us$' | cut -d: -f1)
[ -n "$col" ] || fail "estimates.csv has no compute_time_us column"
cmp -s <(cut -d, -f"$col" --complement "$dir/estimates.csv") \
       <(cut -d, -f"$col" --complement "$dir/replay_estimates.csv") \
  || fail "DDS estimates differ from the offline replay of the same recording"

latency=$(grep -o '"e2e_latency_us": {[^}]*}' "$summary" | sed 's/"e2e_latency_us": //')
say "OK: $received estimates for $samples samples over DDS, none lost or rejected; equal to the offline replay"
say "e2e latency (us): $latency"
say "$(grep -o 'final: .*' "$runs/replay.log" | head -1)"
say "times: base images ${t_base} s (0 = already there), image build ${t_build} s, co-simulation ${t_run} s (compose up to down), total $(( $(now) - t_start )) s"
