// Fuzz target of the sample path from DDS, as estimator_service receives it: CDR bytes ->
// Cyclone's normalisation (the check every received serialised sample goes through) and
// deserialisation into the generated type -> the transport's conversion -> validation -> one
// estimator step.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsrt/endian.h>

#include <memory>
#include <vector>

#include "convert.hpp"
#include "fuzz_targets.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/transport/sample_validation.hpp"

namespace legwheel::fuzz {
namespace {

constexpr uint32_t kXcdr1 = 1;  // the project's types are XCDR1 final (CDR_ENC_VERSION_1)

struct Service {
  RobotDescription robot = LoadRobotDescription(DefaultConfigPath("robot.yaml"));
  EstimatorConfig config = LoadEstimatorConfig(DefaultConfigPath("estimator.yaml"));
  Estimator estimator{robot, config};
  transport::SampleLimits limits;
  Service() {
    limits.max_abs_angle_rad = 100.0;  // as estimator_service (service_main.cpp)
    limits.max_abs_torque_nm = config.limits.max_abs_torque_nm;
    limits.max_abs_gyro_radps = config.limits.max_abs_gyro_radps;
    limits.max_abs_accel_mps2 = config.limits.max_abs_accel_mps2;
  }
};

}  // namespace

int FuzzDdsSample(const uint8_t* data, size_t size) {
  static Service* service = new Service();  // once per process, like the service
  // Encapsulation header: {0, 0} CDR big endian, {0, 1} CDR little endian, then 2 option bytes.
  if (size <= 4 || size > (1u << 16) || data[0] != 0 || data[1] > 1) return 0;
  const bool big_endian = data[1] == 0;
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  std::vector<char> payload(data + 4, data + size);
  const dds_topic_descriptor_t& desc = legwheel_msgs_msg_dds__SensorSample__desc;
  uint32_t offset = 0;
  if (dds_stream_normalize_data(payload.data(), &offset, static_cast<uint32_t>(payload.size()),
                                bswap, kXcdr1, desc.m_ops) == nullptr) {
    return 0;  // rejected by Cyclone, as on receipt
  }
  dds_istream_t is;
  dds_istream_init(&is, static_cast<uint32_t>(payload.size()), payload.data(), kXcdr1);
  transport::detail::DdsSensorSample wire{};
  dds_stream_read(&is, reinterpret_cast<char*>(&wire), desc.m_ops);
  dds_istream_fini(&is);
  SensorSample sample;
  transport::detail::FromDds(wire, &sample);
  if (!transport::ValidateSample(sample, service->limits).ok) return 0;
  ContactEstimate estimate;
  service->estimator.Reset();
  service->estimator.Step(sample, &estimate);
  return 0;
}

}  // namespace legwheel::fuzz
