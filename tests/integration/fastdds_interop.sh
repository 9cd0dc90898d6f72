#!/bin/bash
# A Fast DDS subscriber (second implementation) reads sensor_msgs/Imu from a Cyclone SimBridge.
# Usage: fastdds_interop.sh <fastdds_imu_sub> <dds_peer> <cyclonedds_loopback.xml>
set -u
sub=$1; peer=$2; xml=$3
domain=$(( 10 + ($$ * 17) % 220 ))
export CYCLONEDDS_URI="file://$xml"
"$sub" $domain fastdds_interop 4 & sub_pid=$!
sleep 0.5
"$peer" --role sim --domain $domain --namespace fastdds_interop --seconds 2.5 --connect-timeout 0.1 >/dev/null 2>&1
wait $sub_pid
