#include "dds_tap.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <stdexcept>

#include "legwheel/transport/transport_options.hpp"
#include "legwheel_msgs/msg/ContactEstimate.h"
#include "legwheel_msgs/msg/GroundTruth.h"
#include "legwheel_msgs/msg/SensorSample.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/JointState.h"

namespace legwheel::foxglove {
namespace {

// Reader history per topic: 1 s at 1 kHz absorbs a slow bridge thread; the robot's writers
// are keep-last, so a reader that falls further behind loses samples, never blocks the robot.
constexpr int32_t kReaderDepth = 1000;

// The generated topic descriptor of a ROS 2 type (type name and key layout for matching).
const dds_topic_descriptor_t* Descriptor(const std::string& type) {
  if (type == "legwheel_msgs/msg/SensorSample") return &legwheel_msgs_msg_dds__SensorSample__desc;
  if (type == "legwheel_msgs/msg/GroundTruth") return &legwheel_msgs_msg_dds__GroundTruth__desc;
  if (type == "legwheel_msgs/msg/ContactEstimate") {
    return &legwheel_msgs_msg_dds__ContactEstimate__desc;
  }
  if (type == "sensor_msgs/msg/Imu") return &sensor_msgs_msg_dds__Imu__desc;
  if (type == "sensor_msgs/msg/JointState") return &sensor_msgs_msg_dds__JointState__desc;
  if (type == "rosgraph_msgs/msg/Clock") return &rosgraph_msgs_msg_dds__Clock__desc;
  throw std::invalid_argument("foxglove_bridge: no DDS type for " + type);
}

int32_t Check(int32_t rc, const std::string& what) {
  if (rc < 0) {
    throw std::runtime_error("foxglove_bridge: " + what + ": " + dds_strretcode(rc) + " (" +
                             std::to_string(rc) + ")");
  }
  return rc;
}

uint64_t NowNs() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

}  // namespace

std::vector<TopicSpec> RobotTopics(const std::string& ns) {
  namespace t = transport::topic;
  const std::string prefix = ns.empty() ? "/" : "/" + ns + "/";
  std::vector<TopicSpec> out;
  const std::pair<const char*, const char*> leaves[] = {
      {t::kSensorSample, "legwheel_msgs/msg/SensorSample"},
      {t::kGroundTruth, "legwheel_msgs/msg/GroundTruth"},
      {t::kContactEstimate, "legwheel_msgs/msg/ContactEstimate"},
      {t::kImu, "sensor_msgs/msg/Imu"},
      {t::kJointStates, "sensor_msgs/msg/JointState"}};
  for (const auto& [leaf, type] : leaves) {
    out.push_back({prefix + leaf, transport::MakeTopicName(ns, leaf), type});
  }
  out.push_back({"/clock", t::kClockTopic, "rosgraph_msgs/msg/Clock"});
  return out;
}

DdsTap::DdsTap(uint32_t domain, std::vector<TopicSpec> topics, Callback callback)
    : topics_(std::move(topics)), callback_(std::move(callback)) {
  participant_ = Check(dds_create_participant(domain, nullptr, nullptr), "create participant");
  try {
    waitset_ = Check(dds_create_waitset(participant_), "create waitset");
    guard_ = Check(dds_create_guardcondition(participant_), "create guard condition");
    Check(dds_waitset_attach(waitset_, guard_, 0), "attach guard condition");
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, kReaderDepth);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    for (size_t i = 0; i < topics_.size(); ++i) {
      const TopicSpec& s = topics_[i];
      const int32_t topic =
          dds_create_topic(participant_, Descriptor(s.type), s.dds_topic.c_str(), qos, nullptr);
      if (topic < 0) dds_delete_qos(qos);
      Check(topic, "create topic " + s.dds_topic);
      const int32_t reader = dds_create_reader(participant_, topic, qos, nullptr);
      if (reader < 0) dds_delete_qos(qos);
      Check(reader, "create reader " + s.dds_topic);
      readers_.push_back(reader);
      const int32_t cond = Check(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition");
      Check(dds_waitset_attach(waitset_, cond, static_cast<dds_attach_t>(i + 1)), "attach reader");
    }
    dds_delete_qos(qos);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
  thread_ = std::thread([this] { Loop(); });
}

DdsTap::~DdsTap() {
  stop_ = true;
  dds_set_guardcondition(guard_, true);
  if (thread_.joinable()) thread_.join();
  dds_delete(participant_);
}

void DdsTap::Loop() {
  constexpr int kBatch = 16;
  std::vector<uint8_t> buffer(64 * 1024);
  while (!stop_) {
    dds_attach_t triggered[16];
    const dds_return_t n = dds_waitset_wait(waitset_, triggered, 16, DDS_MSECS(200));
    if (n < 0 || stop_) continue;
    for (size_t i = 0; i < readers_.size(); ++i) {
      ddsi_serdata* samples[kBatch];
      dds_sample_info_t infos[kBatch];
      int32_t got = 0;
      while ((got = dds_takecdr(readers_[i], samples, kBatch, infos, DDS_ANY_STATE)) > 0) {
        const uint64_t now_ns = NowNs();
        for (int32_t k = 0; k < got; ++k) {
          if (infos[k].valid_data) {
            const uint32_t size = ddsi_serdata_size(samples[k]);
            if (buffer.size() < size) buffer.resize(size);
            ddsi_serdata_to_ser(samples[k], 0, size, buffer.data());
            callback_(i, now_ns, buffer.data(), size);
            ++samples_;
          }
          ddsi_serdata_unref(samples[k]);
        }
      }
    }
  }
}

}  // namespace legwheel::foxglove
