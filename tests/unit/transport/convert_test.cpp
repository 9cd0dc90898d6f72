// Conversions plain <-> generated types, without DDS: every field survives both ways.
#include "convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

TEST(Convert, SensorSampleRoundTripIsExact) {
  const SensorSample in = test::MakeSample(42);
  detail::DdsSensorSample wire;
  detail::ToDds(in, &wire);
  SensorSample out;
  detail::FromDds(wire, &out);
  test::ExpectEqual(in, out);
}

TEST(Convert, GroundTruthRoundTripCarriesRobotId) {
  const GroundTruth in = test::MakeTruth(7);
  detail::DdsGroundTruth wire;
  detail::ToDds(in, 3, &wire);
  EXPECT_EQ(wire.robot_id, 3u);
  GroundTruth out;
  detail::FromDds(wire, &out);
  test::ExpectEqual(in, out);
}

TEST(Convert, ContactEstimateRoundTripIsExact) {
  const ContactEstimate in = test::MakeEstimate(9);
  detail::DdsContactEstimate wire;
  detail::ToDds(in, &wire);
  ContactEstimate out;
  detail::FromDds(wire, &out);
  test::ExpectEqual(in, out);
}

TEST(Convert, UnknownEnumsOnTheWireBecomeNoneAndInvalid) {
  detail::DdsContactEstimate wire;
  detail::ToDds(test::MakeEstimate(1), &wire);
  wire.legs[0].segment = 17;
  wire.legs[0].state = 5;
  ContactEstimate out;
  detail::FromDds(wire, &out);
  EXPECT_EQ(out.legs[0].segment, RimSegment::kNone);
  EXPECT_EQ(out.legs[0].state, ContactState::kInvalid);
}

TEST(Convert, RosTimeSplitsSecondsAndNanoseconds) {
  EXPECT_EQ(detail::ToRosTime(12.25).sec, 12);
  EXPECT_EQ(detail::ToRosTime(12.25).nanosec, 250000000u);
  const detail::DdsTime carry = detail::ToRosTime(0.9999999999);  // rounds up to 1 s
  EXPECT_EQ(carry.sec, 1);
  EXPECT_EQ(carry.nanosec, 0u);
  EXPECT_EQ(detail::ToRosTime(-1.0).sec, 0);
  EXPECT_EQ(detail::ToRosTime(NAN).nanosec, 0u);
  for (int k = 0; k < 5000; k += 7) {
    const double t = 0.001 * k;
    EXPECT_NEAR(detail::FromRosTime(detail::ToRosTime(t)), t, 1e-12) << k;
  }
}

TEST(Convert, ImuUsesRosFieldOrderXyzw) {
  const SensorSample s = test::MakeSample(5);
  detail::DdsImu imu;
  char frame[] = "corgi/base_link";
  detail::ToImu(s, detail::ImuCovariance{0.1, 0.2, 0.3}, frame, &imu);
  EXPECT_EQ(imu.orientation.w, s.q_WB[0]);
  EXPECT_EQ(imu.orientation.x, s.q_WB[1]);
  EXPECT_EQ(imu.orientation.y, s.q_WB[2]);
  EXPECT_EQ(imu.orientation.z, s.q_WB[3]);
  EXPECT_EQ(imu.angular_velocity.y, s.gyro_B[1]);
  EXPECT_EQ(imu.linear_acceleration.z, s.accel_B[2]);
  EXPECT_EQ(imu.orientation_covariance[0], 0.1);
  EXPECT_EQ(imu.orientation_covariance[1], 0.0);
  EXPECT_EQ(imu.angular_velocity_covariance[4], 0.2);
  EXPECT_EQ(imu.linear_acceleration_covariance[8], 0.3);
  EXPECT_STREQ(imu.header.frame_id, "corgi/base_link");
}

TEST(Convert, JointStateNamesFollowMotorOrder) {
  detail::JointStateStorage storage;
  detail::DdsJointState js;
  char frame[] = "";
  detail::InitJointState(&storage, frame, &js);
  const SensorSample s = test::MakeSample(11);
  detail::ToJointState(s, &storage, &js);
  ASSERT_EQ(js.name._length, 8u);
  EXPECT_STREQ(js.name._buffer[0], "LF_R");
  EXPECT_STREQ(js.name._buffer[3], "RF_L");
  EXPECT_STREQ(js.name._buffer[7], "LH_L");
  ASSERT_EQ(js.position._length, 8u);
  EXPECT_EQ(js.velocity._length, 0u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(js.position._buffer[i], s.motor_angle_rad[i]);
    EXPECT_EQ(js.effort._buffer[i], s.motor_torque_nm[i]);
  }
}

TEST(Convert, TypeNamesAreRos2Names) {
  EXPECT_STREQ(legwheel_msgs_msg_dds__SensorSample__desc.m_typename,
               "legwheel_msgs::msg::dds_::SensorSample_");
  EXPECT_STREQ(legwheel_msgs_msg_dds__GroundTruth__desc.m_typename,
               "legwheel_msgs::msg::dds_::GroundTruth_");
  EXPECT_STREQ(legwheel_msgs_msg_dds__ContactEstimate__desc.m_typename,
               "legwheel_msgs::msg::dds_::ContactEstimate_");
  EXPECT_STREQ(sensor_msgs_msg_dds__Imu__desc.m_typename, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_STREQ(sensor_msgs_msg_dds__JointState__desc.m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(rosgraph_msgs_msg_dds__Clock__desc.m_typename, "rosgraph_msgs::msg::dds_::Clock_");
}

}  // namespace
}  // namespace legwheel::transport
