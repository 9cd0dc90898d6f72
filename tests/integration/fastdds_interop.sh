#!/bin/bash
# A Fast DDS subscriber (second implementation) reads sensor_msgs/Imu from a Cyclone SimBridge.
# Usage: fastdds_interop.sh <fastdds_imu_sub> <dds_peer> <cyclonedds_loopback.xml>
set -u
sub=$1; peer=$2; xml=$3
domain=$(( 10 + ($$ * 17) % 220 ))
export CYCLONEDDS_URI="file://$xml"
# The subscriber waits up to 15 s for 50 samples and exits as soon as it has them; the Cyclone
# side publishes meanwhile (up to 20 s) and is stopped then. No fixed start delays: on a loaded
# machine either process may take seconds to start and discover the other.
"$sub" $domain fastdds_interop 15 & sub_pid=$!
"$peer" --role sim --domain $domain --namespace fastdds_interop --seconds 20 --connect-timeout 0.1 >/dev/null 2>&1 & peer_pid=$!
wait $sub_pid; status=$?
kill $peer_pid 2>/dev/null; wait $peer_pid 2>/dev/null
exit $status
