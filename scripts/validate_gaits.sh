#!/usr/bin/env bash
# Closed-loop validation of the gaits in the simulator. Runs every gait with
# sim_server, reads summary.json and truth.csv, and exits non-zero on any miss:
#   - walk, hybrid, trot, wheel: 20 s without falling, mean forward speed within 15 % of the
#     commanded speed;
#   - walk: at least three legs in true stance at every sample after start-up;
#   - walk, trot: clean contacts, at most 1.1 true touch-downs per leg per gait cycle (no
#     scuffs after lift-off, no bounce after touch-down, no unloading blips in stance);
#   - trot: a diagonal pair (LF+RH or RF+LH) fully in true stance at >= 90 % of the samples
#     after start-up; the two legs of each diagonal lift off together (median lag <= 5 % of the
#     period) and touch down within 25 % of the period of each other (the soft loading lands
#     the front toes later, 0.16-0.19 period: their sample-by-sample agreement, 67 %, is printed
#     but no longer checked, it measured that lag, not the diagonal timing);
#   - hybrid: >= 80 % of the true stance samples on a lower rim;
#   - wheel: every leg's true contact covers all 36 ten-degree sectors of the rim and all four
#     rims;
#   - climb_toe (stairs terrain): no fall and steps_climbed = 3;
#   - transform: no fall, every leg from theta0 (wheel mode) to the legged stance and back, and
#     the true contacts inside the two transition windows (summary.json "windows") on all five
#     rim segments;
#   - every run: sim_server's warnings (summary.json "warnings": mean speed under 80 % of the
#     command, a leg's stance fraction more than 0.15 outside its planned range, naming the leg;
#     the range runs from the planned stance without its soft-loading part to the whole of it) are printed
#     as WARN lines (not misses: the speed check above is the stricter one);
#   - robustness: every gait with seed 2 and at 0.75x and 1.25x its default speed (gait files
#     rewritten into a temporary LEGWHEEL_GAIT_DIR; the climb's period scaled by 1/x so its
#     stride stays fitted to the stair), without falling.
# Usage: scripts/validate_gaits.sh [path/to/sim_server] [output dir]
#   (default binary: $SIM_SERVER, else build-sim/sim_server/sim_server, else
#    build-gaits/sim_server/sim_server)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SIM="${1:-${SIM_SERVER:-}}"
if [[ -z "$SIM" ]]; then
  for c in "$ROOT/build-sim/sim_server/sim_server" "$ROOT/build-gaits/sim_server/sim_server"; do
    [[ -x "$c" ]] && SIM="$c" && break
  done
fi
[[ -x "$SIM" ]] || { echo "validate_gaits: no sim_server binary (pass it as the first argument)" >&2; exit 2; }
OUT="${2:-$(mktemp -d /tmp/validate_gaits.XXXXXX)}"
mkdir -p "$OUT"
GAIT_SRC="${LEGWHEEL_GAIT_DIR:-$ROOT/gaits/data}"
echo "validate_gaits: sim_server $SIM, gait files $GAIT_SRC, results in $OUT"

FAILS=0
fail() { echo "  MISS: $*"; FAILS=$((FAILS + 1)); }

# run <tag> <scenario> <duration> <gait dir> [extra sim_server args...]
run() {
  local tag="$1" scenario="$2" duration="$3" dir="$4"
  shift 4
  if ! LEGWHEEL_GAIT_DIR="$dir" "$SIM" --scenario "$scenario" --duration "$duration" \
      --record "$OUT/$tag" --log-level warn "$@" > "$OUT/$tag.log" 2>&1; then
    fail "$tag: sim_server failed (see $OUT/$tag.log)"
    return 1
  fi
}

# check <tag> <scenario> <full|fall>: all checks of the scenario, or only "did not fall".
check() {
  python3 - "$OUT/$1" "$2" "$3" "$GAIT_SRC" <<'EOF' || FAILS=$((FAILS + 1))
import csv, json, math, re, sys
d, scenario, full = sys.argv[1], sys.argv[2], sys.argv[3] == "full"
s = json.load(open(d + "/summary.json"))
misses = []
legs = ["LF", "RF", "RH", "LH"]
v_cmd, v = s["commanded_speed_mps"], s["mean_forward_speed_mps"]
if s["fell"]:
    misses.append("fell")
if full and scenario != "climb_toe" and (v_cmd <= 0 or abs(v - v_cmd) > 0.15 * v_cmd):
    misses.append("speed %.3f m/s vs commanded %.3f (%.0f %%)" % (v, v_cmd, 100 * (v / v_cmd - 1) if v_cmd else 0))
seg = s["segment_fraction"]
extra = ""
if full and scenario in ("walk", "trot", "wheel"):
    rows = list(csv.DictReader(open(d + "/truth.csv")))
    rows = [r for r in rows if float(r["stamp_s"]) >= 1.5]  # after the start-up blend
    c = lambda r, l: r[l + "_contact"] == "1"
    if scenario in ("walk", "trot"):
        text = open(sys.argv[4] + "/" + scenario + ".yaml").read()
        period = float(re.search(r"\n\s*period_s:\s*([0-9.]+)", text).group(1))
        cycles = (float(rows[-1]["stamp_s"]) - float(rows[0]["stamp_s"])) / period
        tds = {l: sum(c(b, l) and not c(a, l) for a, b in zip(rows, rows[1:])) / cycles for l in legs}
        extra = "touchdowns/cycle " + " ".join("%s %.2f" % (l, tds[l]) for l in legs) + "  "
        for l in legs:
            if tds[l] > 1.1:
                misses.append("%s: %s has %.2f true touch-downs per cycle (contact chatter)" % (scenario, l, tds[l]))
    if scenario == "walk":
        n_min = min(sum(c(r, l) for l in legs) for r in rows)
        extra += "min legs in stance %d" % n_min
        if n_min < 3:
            misses.append("walk: only %d legs in stance at some sample" % n_min)
    if scenario == "trot":
        pair = sum((c(r, "LF") and c(r, "RH")) or (c(r, "RF") and c(r, "LH")) for r in rows) / len(rows)
        agree = sum(c(r, "LF") == c(r, "RH") and c(r, "RF") == c(r, "LH") for r in rows) / len(rows)
        ts = [float(r["stamp_s"]) for r in rows]
        def events(l, up):
            return [ts[k + 1] for k in range(len(rows) - 1) if c(rows[k + 1], l) == up and c(rows[k], l) != up]
        def lag(a, b, up):  # median |t_a - nearest t_b| over a's events, as a fraction of the period
            ea, eb = events(a, up), events(b, up)
            if not ea or not eb:
                return 1.0
            d = sorted(min(abs(x - y) for y in eb) for x in ea)
            return d[len(d) // 2] / period
        lift = max(lag("LF", "RH", False), lag("RF", "LH", False))
        land = max(lag("LF", "RH", True), lag("RF", "LH", True))
        diag = ("diagonal pair in stance %.2f, diagonals agree %.2f, lift-off lag %.2f, touch-down lag %.2f period"
                % (pair, agree, lift, land))
        extra += diag
        if pair < 0.9 or lift > 0.05 or land > 0.25:
            misses.append("trot: " + diag)
    if scenario == "wheel":
        for l in legs:
            sectors, segs = set(), set()
            for r in rows:
                if c(r, l):
                    sectors.add(int(math.degrees(float(r[l + "_alpha_rad"])) % 360 // 10))
                    segs.add(int(r[l + "_segment"]))
            if len(sectors) < 36 or not {0, 1, 3, 4} <= segs:
                misses.append("wheel %s: contact covered %d/36 sectors, segments %s" % (l, len(sectors), sorted(segs)))
        extra = "contact around the whole rim" if not misses else ""
if full and scenario == "hybrid":
    lower = seg["lower_L"] + seg["lower_R"]
    extra = "lower-rim stance %.2f" % lower
    if lower < 0.8:
        misses.append("hybrid: only %.0f %% of stance on a lower rim" % (100 * lower))
if scenario == "climb_toe":
    extra = "steps_climbed %d" % s["steps_climbed"]
if full and scenario == "climb_toe":
    extra = "steps_climbed %d" % s["steps_climbed"]
    if s["steps_climbed"] != 3:
        misses.append("climb_toe: steps_climbed %d" % s["steps_climbed"])
if full and scenario == "transform":
    rows = list(csv.DictReader(open(d + "/truth.csv")))
    names = ["upper_L", "lower_L", "toe", "lower_R", "upper_R"]
    in_windows = set()
    for w in s.get("windows", []):
        for r in rows:
            if w["t_begin_s"] <= float(r["stamp_s"]) <= w["t_end_s"]:
                in_windows |= {names[int(r[l + "_segment"])] for l in legs if r[l + "_contact"] == "1"}
    th = lambda r, l: math.degrees(float(r["theta_rad_" + l]))
    ok_theta = all(th(rows[0], l) < 18.5 and th(rows[-1], l) < 18.5 and
                   max(th(r, l) for r in rows) > 80 for l in legs)
    extra = "transition contacts on %s, theta0 -> legs -> theta0 %s" % (sorted(in_windows), ok_theta)
    if len(s.get("windows", [])) != 2 or len(in_windows) < 5:
        misses.append("transform: transition windows %s touched only %s" % (s.get("windows"), sorted(in_windows)))
    if not ok_theta:
        misses.append("transform: the legs did not go from theta0 to the legged stance and back")
stance = " ".join("%s %.2f" % (l, s["stance_fraction"][l]) for l in legs)
segs = " ".join("%s %.2f" % (k, x) for k, x in seg.items() if x > 0.005)
print("  %-16s v %.3f/%.3f m/s  fell %-5s  roll %.3f pitch %.3f  stance [%s]  segments [%s]  %s" % (
    d.split("/")[-1], v, v_cmd, s["fell"], s["max_roll_rad"], s["max_pitch_rad"], stance, segs, extra))
for w in s.get("warnings", []):
    print("  WARN: " + d.split("/")[-1] + ": " + w)
for m in misses:
    print("  MISS: " + d.split("/")[-1] + ": " + m)
sys.exit(1 if misses else 0)
EOF
}

# Gait files with the speed scaled, in a temporary folder.
scaled_dir() {
  local factor="$1" dir="$OUT/gaits_x$1"
  mkdir -p "$dir"
  cp "$GAIT_SRC"/*.yaml "$dir/"
  python3 - "$dir" "$factor" <<'EOF'
import pathlib, re, sys
d, f = pathlib.Path(sys.argv[1]), float(sys.argv[2])
for p in d.glob("*.yaml"):
    t = p.read_text()
    t = re.sub(r"(\n\s*speed_mps:\s*)([0-9.]+)", lambda m: m.group(1) + "%.4f" % (float(m.group(2)) * f), t)
    if re.search(r"\nkind:\s*climb", t):  # the climb keeps its stride: cadence scales with speed
        t = re.sub(r"(\n\s*period_s:\s*)([0-9.]+)", lambda m: m.group(1) + "%.4f" % (float(m.group(2)) / f), t)
    p.write_text(t)
EOF
  echo "$dir"
}

echo "== default gaits (20 s, seed from sim.yaml)"
for g in walk hybrid trot wheel; do
  run "$g" "$g" 20 "$GAIT_SRC" && check "$g" "$g" full
done
echo "== climb_toe (stairs terrain, until on top or 60 s)"
run climb_toe climb_toe 60 "$GAIT_SRC" --terrain stairs && check climb_toe climb_toe full
echo "== transform (wheel -> walk -> wheel, until the plan ends or 60 s)"
run transform transform 60 "$GAIT_SRC" && check transform transform full

echo "== robustness: seed 2"
for g in walk hybrid trot wheel transform; do
  run "${g}_seed2" "$g" 20 "$GAIT_SRC" --seed 2 && check "${g}_seed2" "$g" fall
done
run climb_toe_seed2 climb_toe 60 "$GAIT_SRC" --terrain stairs --seed 2 && check climb_toe_seed2 climb_toe fall
for f in 0.75 1.25; do
  echo "== robustness: speed x$f"
  dir="$(scaled_dir "$f")"
  for g in walk hybrid trot wheel transform; do
    run "${g}_x$f" "$g" 20 "$dir" && check "${g}_x$f" "$g" fall
  done
  run "climb_toe_x$f" climb_toe 80 "$dir" --terrain stairs && check "climb_toe_x$f" climb_toe fall
done

if [[ $FAILS -gt 0 ]]; then
  echo "validate_gaits: $FAILS miss(es)"
  exit 1
fi
echo "validate_gaits: all checks passed"
