#!/usr/bin/env bash
# Install check: `cmake --install` puts the executables and the shipped data in a prefix, and
# the installed executables read the installed config and gait files (not the source tree's).
#   install_check.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d /tmp/legwheel_install_XXXXXX)
trap 'rm -rf "$prefix"' EXIT
unset LEGWHEEL_CONFIG_DIR LEGWHEEL_GAIT_DIR
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; exit 1; }
rm -f "$prefix.log"
fail() { echo "install_check: FAIL: $*"; exit 1; }
for f in bin/sim_server bin/estimator_replay bin/model_info share/legwheel/config/robot.yaml \
         share/legwheel/config/sim.yaml share/legwheel/config/estimator.yaml \
         share/legwheel/gaits/trot.yaml; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
# 1. The installed sim_server runs a short trot and the installed replay reads the recording.
"$prefix/bin/sim_server" --scenario trot --duration 0.3 --mode offline --record "$prefix/rec" \
  --log-level warn || fail "installed sim_server did not run"
"$prefix/bin/estimator_replay" "$prefix/rec" --settle 0.1 > /dev/null 2>&1 ||
  fail "installed estimator_replay did not run"
# 2. It reads the installed files: a broken installed file must stop it, naming that file.
cfg="$prefix/share/legwheel/config/sim.yaml"
sed -i 's/^\(  control_rate_hz:\).*/\1 -5/' "$cfg"
if out=$("$prefix/bin/sim_server" --scenario stand --duration 0.01 --mode offline 2>&1); then
  fail "sim_server accepted a broken installed sim.yaml"
fi
grep -q "$cfg" <<< "$out" || fail "the error does not name the installed sim.yaml: $out"
grep -q "control_rate_hz" <<< "$out" || fail "the error does not name the key: $out"
gait="$prefix/share/legwheel/gaits/walk.yaml"
echo "no_such_key: 1" >> "$gait"
if out=$(LEGWHEEL_CONFIG_DIR="$(dirname "$0")/../../config" \
         "$prefix/bin/sim_server" --scenario walk --duration 0.01 --mode offline 2>&1); then
  fail "sim_server accepted a broken installed walk.yaml"
fi
grep -q "$gait" <<< "$out" || fail "the error does not name the installed walk.yaml: $out"
echo "install_check: OK (prefix $prefix)"
