// The DDS side of the bridge: one Cyclone reader per topic of the robot (rt/<ns>/..., rt/clock),
// taking samples in their serialized form. The serialized sample, with its 4-byte encapsulation
// header (XCDR1), is exactly a ROS 2 CDR message, so it is forwarded as is.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace legwheel::foxglove {

/// One bridged topic.
struct TopicSpec {
  std::string ros_topic;  ///< /<ns>/imu, /clock
  std::string dds_topic;  ///< rt/<ns>/imu, rt/clock
  std::string type;       ///< ROS 2 type name, e.g. sensor_msgs/msg/Imu
};

/// The robot's topics under namespace `ns` (already normalised; "" = none).
std::vector<TopicSpec> RobotTopics(const std::string& ns);

/// Reads every topic on `domain` in a thread of its own and hands each sample to the callback
/// (called on that thread): topic index, receive time (system clock, ns), CDR bytes.
class DdsTap {
 public:
  using Callback =
      std::function<void(size_t topic, uint64_t receive_time_ns, const uint8_t* cdr, size_t size)>;
  /// Creates the participant and readers (reliable, keep-last 1000, volatile, XCDR1) and starts
  /// the reading thread. Throws std::runtime_error naming the topic or call that failed.
  DdsTap(uint32_t domain, std::vector<TopicSpec> topics, Callback callback);
  ~DdsTap();
  DdsTap(const DdsTap&) = delete;
  DdsTap& operator=(const DdsTap&) = delete;

  const std::vector<TopicSpec>& topics() const { return topics_; }
  uint64_t samples() const { return samples_.load(); }

 private:
  void Loop();
  std::vector<TopicSpec> topics_;
  Callback callback_;
  int32_t participant_ = 0;
  int32_t waitset_ = 0;
  int32_t guard_ = 0;
  std::vector<int32_t> readers_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> samples_{0};
  std::thread thread_;
};

}  // namespace legwheel::foxglove
