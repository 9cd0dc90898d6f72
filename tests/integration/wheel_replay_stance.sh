#!/bin/bash
# Wheel mode end to end offline: sim_server rolls 8 s on the theta0 stop, estimator_replay runs
# the shipped estimator over the recording; the final detector must see every rolling leg in
# stance (the motor torques carry no contact signature at the stop, so this exercises the stop
# fallback together with the online adaptation, whose payload estimate is held at the stop).
# Usage: wheel_replay_stance.sh <sim_server> <estimator_replay>
set -eu
sim=$1
replay=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$sim" --scenario wheel --duration 8 --seed 1 --record "$dir" --log-level warn
"$replay" "$dir" --settle 2 --json "$dir/metrics.json" > "$dir/replay.log" 2>&1
python3 - "$dir/metrics.json" <<'PY'
import json, sys
final = json.load(open(sys.argv[1]))["final"]
acc = final["single_leg_accuracy"]
print(f"wheel replay, final detector: single-leg {acc * 100:.2f} %, overall "
      f"{final['overall_accuracy'] * 100:.2f} %")
sys.exit(0 if acc >= 0.99 else 1)
PY
