#!/bin/bash
# Wheel mode with one leg lifted on purpose, end to end offline: sim_server runs the wheel_lift
# scenario through the hold (LF's wheel in the air while the three other legs carry the body),
# estimator_replay runs the shipped estimator over the recording. The truth must show LF off
# the ground for at least 1 s, and the final detector must report LF in swing for at least
# 95 % of those samples (LF rests on the theta0 stop: the stop fallback must let it go).
# Usage: wheel_lift_replay.sh <sim_server> <estimator_replay>
set -eu
sim=$1
replay=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$sim" --scenario wheel_lift --duration 10.5 --seed 1 --record "$dir" --log-level warn
"$replay" "$dir" --settle 2 > "$dir/replay.log" 2>&1
python3 - "$dir" <<'PY'
import csv, sys
d = sys.argv[1]
truth = list(csv.DictReader(open(f"{d}/truth.csv")))
est = {r["seq"]: r for r in csv.DictReader(open(f"{d}/estimates.csv"))}
air = [r for r in truth if float(r["stamp_s"]) > 2.0 and float(r["LF_contact"]) < 0.5]
seen = sum(1 for r in air if r["seq"] in est and int(est[r["seq"]]["LF_state"]) != 1)
print(f"wheel_lift: LF off the ground {len(air)} ms, seen in swing {seen} ms")
sys.exit(0 if len(air) >= 1000 and seen >= 0.95 * len(air) else 1)
PY
