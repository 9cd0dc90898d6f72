// An independent second DDS implementation as a ROS 2 tool would be: a Fast DDS 2.9 (ROS 2's
// default middleware) subscriber of rt/<ns>/imu with the ROS type name sensor_msgs::msg::dds_::Imu_
// and the sensor_data QoS (best effort, keep last 5). Its type support is hand-written here from
// the ROS 2 definition of sensor_msgs/Imu (not generated from the project's IDL). Loopback only,
// unicast discovery to 127.0.0.1. Prints how many samples it decoded and the first one; exit 0 if
// at least one plausible sample (unit quaternion, gravity on z) arrived within --seconds.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <thread>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

struct Imu {  // sensor_msgs/Imu field order
  int32_t sec = 0;
  uint32_t nanosec = 0;
  std::string frame_id;
  double orientation[4]{};  // x, y, z, w
  double orientation_covariance[9]{};
  double angular_velocity[3]{};
  double angular_velocity_covariance[9]{};
  double linear_acceleration[3]{};
  double linear_acceleration_covariance[9]{};
};

class ImuType : public fdds::TopicDataType {
 public:
  ImuType() {
    setName("sensor_msgs::msg::dds_::Imu_");
    m_typeSize = 4 + 512 + 4 * 8 + 3 * 9 * 8 + 2 * 3 * 8 + 64;
    m_isGetKeyDefined = false;
  }
  bool serialize(void*, SerializedPayload_t*) override { return false; }  // read-only
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    Imu* m = static_cast<Imu*>(data);
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
      cdr >> m->sec >> m->nanosec >> m->frame_id;
      cdr.deserializeArray(m->orientation, 4);
      cdr.deserializeArray(m->orientation_covariance, 9);
      cdr.deserializeArray(m->angular_velocity, 3);
      cdr.deserializeArray(m->angular_velocity_covariance, 9);
      cdr.deserializeArray(m->linear_acceleration, 3);
      cdr.deserializeArray(m->linear_acceleration_covariance, 9);
    } catch (...) {
      return false;
    }
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [this] { return m_typeSize; };
  }
  void* createData() override { return new Imu(); }
  void deleteData(void* data) override { delete static_cast<Imu*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: fastdds_imu_sub <domain> <namespace> <seconds>\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const std::string topic_name = std::string("rt/") + argv[2] + "/imu";
  const double seconds = std::atof(argv[3]);

  fdds::DomainParticipantQos pqos;
  pqos.name("fastdds_imu_sub");
  pqos.transport().use_builtin_transports = false;  // no shared memory, no other interfaces
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;  // Cyclone's participants use indices 0..30
  pqos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t lo;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(lo, 127, 0, 0, 1);
  pqos.wire_protocol().builtin.initialPeersList.push_back(lo);
  pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(lo);
  pqos.wire_protocol().default_unicast_locator_list.push_back(lo);
  pqos.wire_protocol().builtin.avoid_builtin_multicast = true;

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(domain, pqos);
  if (participant == nullptr) {
    std::fprintf(stderr, "cannot create Fast DDS participant\n");
    return 1;
  }
  fdds::TypeSupport type(new ImuType());
  type.register_type(participant);
  fdds::Topic* topic =
      participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
  rqos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // ROS sensor_data profile
  rqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rqos.history().depth = 5;
  fdds::DataReader* reader = sub->create_datareader(topic, rqos);
  if (topic == nullptr || reader == nullptr) {
    std::fprintf(stderr, "cannot create Fast DDS topic/reader on %s\n", topic_name.c_str());
    return 1;
  }

  Imu m, first;
  fdds::SampleInfo info;
  long count = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(seconds * 1000));
  // Until kEnough samples came (a few ms of the 1 kHz stream once matched) or the deadline: on a
  // loaded machine discovery takes what it takes, so the wait is for the samples, not a time.
  constexpr long kEnough = 50;
  while (count < kEnough && std::chrono::steady_clock::now() < deadline) {
    while (reader->take_next_sample(&m, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (count++ == 0) first = m;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);

  std::printf("fastdds: %ld sensor_msgs/Imu samples on %s\n", count, topic_name.c_str());
  if (count == 0) return 1;
  const double* q = first.orientation;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  std::printf(
      "first: stamp %d.%09u frame_id '%s' orientation (x y z w) %.4f %.4f %.4f %.4f "
      "angular_velocity %.4f %.4f %.4f linear_acceleration %.4f %.4f %.4f\n",
      first.sec, first.nanosec, first.frame_id.c_str(), q[0], q[1], q[2], q[3],
      first.angular_velocity[0], first.angular_velocity[1], first.angular_velocity[2],
      first.linear_acceleration[0], first.linear_acceleration[1], first.linear_acceleration[2]);
  const bool plausible = std::fabs(norm - 1.0) < 1e-6 &&
                         std::fabs(first.linear_acceleration[2] - 9.81) < 1.0 &&
                         first.frame_id.find("base_link") != std::string::npos;
  std::printf(plausible ? "fastdds interop passed\n" : "fastdds: implausible Imu values\n");
  return plausible ? 0 : 1;
}
