#!/bin/bash
# Wire check with an independent RTPS decoder (tshark's dissector): runs a dds_peer sim and a
# dds_peer echo over loopback on a private domain, captures lo, and checks that the topic and
# type names announced in discovery are the ROS 2 ones. Exit 77 (skip) without tshark or
# capture rights. Usage: wire_check.sh <dds_peer> <cyclonedds_loopback.xml>
# WIRE_CHECK_DOMAIN=<id> picks the domain (default: one derived from the process id).
set -u
peer=$1
xml=$2
command -v tshark >/dev/null || { echo "tshark not installed: skipped"; exit 77; }
domain=${WIRE_CHECK_DOMAIN:-$(( 10 + ($$ * 13) % 220 ))}
ns="wire_check"
dir=$(mktemp -d)
# WIRE_CHECK_KEEP=1 keeps the capture and logs of a failed run (the folder is printed).
trap 'kill $cap_pid $echo_pid 2>/dev/null; if [ "${status:-0}" != 0 ] && [ "${WIRE_CHECK_KEEP:-0}" = 1 ]; then echo "kept: $dir"; else rm -rf "$dir"; fi' EXIT
export CYCLONEDDS_URI="file://$xml"
# RTPS ports of this domain: 7400 + 250 * domain + [0, 250).
lo=$(( 7400 + 250 * domain )); hi=$(( lo + 249 ))
tshark -i lo -q -w "$dir/cap.pcapng" -f "udp portrange $lo-$hi" 2>"$dir/tshark.err" &
cap_pid=$!
# Wait until the capture runs: tshark logs "Capture started." when its capture child (dumpcap)
# has opened lo with the filter. Its "Capturing on 'Loopback: lo'" comes before dumpcap is even
# started, and waiting for that one lost the discovery of a run whenever dumpcap was slow to
# start (on a loaded machine: the check then failed, the sensor_sample and ground_truth
# announcements missing). tshark takes 3.5-6 s to get there on this 2-core machine at load 12:
# up to 30 s, unless it gives up before.
for _ in $(seq 300); do
  grep -q "Capture started" "$dir/tshark.err" && break
  kill -0 $cap_pid 2>/dev/null || break
  sleep 0.1
done
grep -q "Capture started" "$dir/tshark.err" || { cat "$dir/tshark.err"; echo "cannot capture on lo (tshark exited or did not start within 30 s): skipped"; exit 77; }
"$peer" --role echo --domain $domain --namespace $ns >"$dir/echo.log" 2>&1 &
echo_pid=$!
"$peer" --role sim --domain $domain --namespace $ns --seconds 1 >"$dir/sim.log" 2>&1
cat "$dir/sim.log"
sleep 0.5
kill $echo_pid; wait $echo_pid 2>/dev/null
kill $cap_pid; wait $cap_pid 2>/dev/null
# RTPS has no port of its own in tshark: it is found by a heuristic, which by default runs only
# when no dissector is registered for the UDP port. Some domains' ports are registered to other
# protocols (domain 82: 27910 is Quake II, the first participant's discovery port; domain 26:
# 13910), and then that participant's discovery is not decoded, its topics stay unknown and the
# check fails. So the heuristics run first.
rtps=(-o udp.try_heuristic_first:TRUE)
tshark -r "$dir/cap.pcapng" "${rtps[@]}" -Y rtps -T fields -e rtps.param.topicName -e rtps.param.typeName \
  2>/dev/null | tr ',\t' '\n\n' | grep -v '^$' | sort -u > "$dir/names.txt"
echo "names on the wire:"; cat "$dir/names.txt"
status=0
for want in \
  "rt/$ns/sensor_sample" "legwheel_msgs::msg::dds_::SensorSample_" \
  "rt/$ns/ground_truth" "legwheel_msgs::msg::dds_::GroundTruth_" \
  "rt/$ns/contact_estimate" "legwheel_msgs::msg::dds_::ContactEstimate_" \
  "rt/$ns/imu" "sensor_msgs::msg::dds_::Imu_" \
  "rt/$ns/joint_states" "sensor_msgs::msg::dds_::JointState_" \
  "rt/clock" "rosgraph_msgs::msg::dds_::Clock_"; do
  if ! grep -qxF "$want" "$dir/names.txt"; then echo "MISSING on the wire: $want"; status=1; fi
done
[ $status = 0 ] && echo "wire check passed: ROS 2 topic and type names"
# Payloads of the standard types, decoded by an independent CDR decoder from the ROS definitions.
tshark -r "$dir/cap.pcapng" "${rtps[@]}" -Y "rtps.sm.id == 0x15" -T fields -e rtps.param.topicName \
  -e rtps.param.serialize.encap_kind -e rtps.issueData 2>/dev/null > "$dir/data.txt"
python3 "$(dirname "$0")/decode_ros_cdr.py" "$dir/data.txt" || status=1
if [ $status != 0 ]; then  # what the capture holds, to tell a capture problem from a DDS one
  echo "tshark:"; grep -v "^Running as" "$dir/tshark.err"
  echo "echo: $(cat "$dir/echo.log")"
  echo "packets by protocol and RTPS submessages:"
  tshark -r "$dir/cap.pcapng" "${rtps[@]}" -T fields -e _ws.col.Protocol -e _ws.col.Info \
    2>/dev/null | sort | uniq -c | sort -rn | head -20
fi
exit $status
