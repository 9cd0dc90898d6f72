// Options shared by both ends of the DDS link: domain, ROS 2 namespace, robot id, topic names
// and the QoS of every topic. No DDS types here (the generated IDL code stays in transport/src).
//
// Topic names follow the ROS 2 mapping: ROS topic /<ns>/<leaf> is DDS topic "rt/<ns>/<leaf>".
// With namespace "corgi": rt/corgi/sensor_sample, rt/corgi/ground_truth,
// rt/corgi/contact_estimate, rt/corgi/imu, rt/corgi/joint_states; the clock is global:
// rt/clock (ROS /clock, read by nodes with use_sim_time).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace legwheel::transport {

/// Thrown at set-up when a DDS entity cannot be created or an option is invalid. The message
/// names the entity, the topic and the Cyclone return code.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where and as whom a process talks.
struct TransportOptions {
  uint32_t domain_id = 0;       ///< DDS domain (0..232); see DefaultDomainId()
  std::string ns = "corgi";     ///< ROS 2 namespace without slashes at the ends ("" = none)
  uint32_t robot_id = 0;        ///< written into every sample; samples of other ids are ignored
  bool publish_clock = true;    ///< sim side: publish rosgraph_msgs/Clock on rt/clock (turn off for
                                ///< the second robot when two simulators share a domain)
  bool publish_ros_std = true;  ///< sim side: publish sensor_msgs/Imu and sensor_msgs/JointState
};

/// ROS_DOMAIN_ID from the environment if set and valid (plain Cyclone ignores it), else 0.
uint32_t DefaultDomainId();

/// Throws TransportError naming the namespace if it is not a valid ROS 2 namespace body
/// (tokens of [A-Za-z0-9_] separated by single '/', not starting with a digit; leading and
/// trailing '/' are accepted and stripped). Returns the stripped namespace.
std::string NormalizeNamespace(const std::string& ns);

/// DDS topic name of ROS topic /<ns>/<leaf>: "rt/<ns>/<leaf>" ("rt/<leaf>" if ns is empty).
/// `ns` must already be normalised.
std::string MakeTopicName(const std::string& ns, const std::string& leaf);

/// The topic leaves of the project (ROS topic names relative to the namespace).
namespace topic {
constexpr const char* kSensorSample = "sensor_sample";        ///< legwheel_msgs/SensorSample
constexpr const char* kGroundTruth = "ground_truth";          ///< legwheel_msgs/GroundTruth
constexpr const char* kContactEstimate = "contact_estimate";  ///< legwheel_msgs/ContactEstimate
constexpr const char* kImu = "imu";                           ///< sensor_msgs/Imu
constexpr const char* kJointStates = "joint_states";          ///< sensor_msgs/JointState
constexpr const char* kClockTopic = "rt/clock";               ///< rosgraph_msgs/Clock (global)
}  // namespace topic

/// QoS of one topic end. Durability is always VOLATILE, data representation XCDR1 (as
/// rmw_cyclonedds), liveliness automatic.
struct QosProfile {
  bool reliable = true;  ///< RELIABLE (true) or BEST_EFFORT
  int depth = 10;        ///< KEEP_LAST depth (>= 1)
};

/// QoS per topic, chosen so that
///  - the 1 kHz loop never waits for a retransmission: sensor_sample and contact_estimate are
///    BEST_EFFORT. Reliable delivery is in order, so one lost packet held every later sample
///    back until a heartbeat / NACK / retransmit cycle repaired it (at 10 % loss: 45 ms per
///    sample on average, up to the 1 s estimate timeout). Instead, lockstep resends a sample
///    whose estimate is late (the estimator answers a repeated seq with the same estimate) and
///    realtime bridges or resets on the gap (EstimatorLink);
///  - realtime never blocks the simulator: every writer is KEEP_LAST with a small depth;
///  - ROS 2 tools match the standard topics: those writers are RELIABLE, which serves both the
///    ROS default profile (RELIABLE, KEEP_LAST 10) and sensor_data (BEST_EFFORT, KEEP_LAST 5).
///    A ROS 2 reader of sensor_sample / contact_estimate needs the sensor_data profile.
namespace qos {
/// sensor_sample writer (sim).
constexpr QosProfile kSensorSample{false, 10};
/// sensor_sample reader (estimator): needs backlog_max_samples >= 1 (EstimatorLinkOptions);
/// returns a history of max(backlog_max_samples + 1, 64) samples. A longer backlog is stale
/// and dropped but for its newest sample anyway, and what the history holds while the
/// estimator is stopped sits in Cyclone's receive thread's malloc arena, whose resident size
/// keeps the largest backlog ever held (measured: a 0.3 s SIGSTOP with a 100-sample history
/// added 100 kB to the estimator for good); 64 still holds the copies a lockstep simulator
/// resends (about 4 ms apart) while the estimator stalls for up to ~200 ms, so the first copy
/// is the one answered and the stall counts as round trip, not loss recovery.
constexpr QosProfile SensorSampleReader(int backlog_max_samples) {
  return QosProfile{false, backlog_max_samples + 1 > 64 ? backlog_max_samples + 1 : 64};
}
/// ground_truth: evaluation consumers only; same as the ROS default profile.
constexpr QosProfile kGroundTruth{true, 10};
/// contact_estimate writer (estimator).
constexpr QosProfile kContactEstimateWriter{false, 10};
/// contact_estimate reader (sim): deep, so a realtime tick that drains late loses no estimate.
constexpr QosProfile kContactEstimateReader{false, 256};
/// sensor_msgs/Imu and JointState writers: reliable (serves sensor_data readers too), depth 5 as
/// the sensor_data profile.
constexpr QosProfile kRosSensor{true, 5};
/// rosgraph_msgs/Clock writer: depth 1, only the latest time matters (ROS ClockQoS).
constexpr QosProfile kClock{true, 1};
}  // namespace qos

}  // namespace legwheel::transport
