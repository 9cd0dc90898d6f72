// Internal: conversions between the plain structs (types.hpp) and the generated IDL types.
// The only header of the project that includes generated code; used by transport/src and the
// transport's own tests. None of these functions allocates.
#pragma once

#include <array>
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"
#include "legwheel/types.hpp"
#include "legwheel_msgs/msg/ContactEstimate.h"
#include "legwheel_msgs/msg/GroundTruth.h"
#include "legwheel_msgs/msg/SensorSample.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/JointState.h"

namespace legwheel::transport::detail {

using DdsSensorSample = legwheel_msgs_msg_dds__SensorSample_;
using DdsGroundTruth = legwheel_msgs_msg_dds__GroundTruth_;
using DdsContactEstimate = legwheel_msgs_msg_dds__ContactEstimate_;
using DdsImu = sensor_msgs_msg_dds__Imu_;
using DdsJointState = sensor_msgs_msg_dds__JointState_;
using DdsClock = rosgraph_msgs_msg_dds__Clock_;
using DdsTime = builtin_interfaces_msg_dds__Time_;

void ToDds(const SensorSample& in, DdsSensorSample* out);
void FromDds(const DdsSensorSample& in, SensorSample* out);
/// `robot_id` fills the wire field the plain GroundTruth lacks.
void ToDds(const GroundTruth& in, uint32_t robot_id, DdsGroundTruth* out);
void FromDds(const DdsGroundTruth& in, GroundTruth* out);
void ToDds(const ContactEstimate& in, DdsContactEstimate* out);
/// Unknown enum values on the wire become RimSegment::kNone / ContactState::kInvalid.
void FromDds(const DdsContactEstimate& in, ContactEstimate* out);

/// builtin_interfaces/Time of a time in seconds: sec = floor(t), nanosec rounded (carry handled);
/// negative or non-finite times give {0, 0}; times beyond int32 saturate.
DdsTime ToRosTime(double t_s);
/// Seconds of a builtin_interfaces/Time.
double FromRosTime(const DdsTime& t);

/// Optional diagonal covariances for sensor_msgs/Imu (ROS: all zero = unknown).
struct ImuCovariance {
  double orientation_var = 0.0;          ///< rad^2
  double angular_velocity_var = 0.0;     ///< (rad/s)^2
  double linear_acceleration_var = 0.0;  ///< (m/s^2)^2
};

/// sensor_msgs/Imu from a sample: orientation (x, y, z, w) = q_WB, angular_velocity = gyro_B,
/// linear_acceleration = accel_B. header.frame_id points at `frame_id` (must outlive *out).
void ToImu(const SensorSample& in, const ImuCovariance& cov, char* frame_id, DdsImu* out);

/// Storage the JointState sequences point into (no allocation per sample).
struct JointStateStorage {
  std::array<char*, kNumMotors> names{};  ///< "LF_R", "LF_L", ..., owned elsewhere (static)
  std::array<double, kNumMotors> position{};
  std::array<double, kNumMotors> effort{};
};
/// Prepares *out so its sequences point into *storage (call once; `frame_id` must outlive it).
void InitJointState(JointStateStorage* storage, char* frame_id, DdsJointState* out);
/// sensor_msgs/JointState from a sample: names LF_R..LH_L (motor order of types.hpp), position =
/// motor angles, effort = motor torques, velocity empty (not measured).
void ToJointState(const SensorSample& in, JointStateStorage* storage, DdsJointState* out);

}  // namespace legwheel::transport::detail
