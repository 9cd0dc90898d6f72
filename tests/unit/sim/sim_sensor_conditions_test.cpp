// Sensor conditions of the simulator (sensors.noise_scale.*, biases, torque offset and
// torque-constant error): config keys and what the sensors report. Real simulation, no mocks.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

using test::Config;
using test::kDeg;
using test::Robot;

// 30 ticks of a fixed-body robot in a fixed pose; the last sensor sample.
SensorSample LastSample(const SimConfig& cfg) {
  gaits::InitialPose pose;
  for (auto& l : pose.legs) l = {100.0 * kDeg, 10.0 * kDeg};
  pose.body_height_m = 1.0;
  SimConfig c = cfg;
  c.physics.fixed_body = true;
  Simulation sim(Robot(), c, pose);
  MotorCommand cmd;
  SensorSample s;
  GroundTruth t;
  for (int k = 0; k < 30; ++k) sim.Step(cmd, &s, &t);
  return s;
}

TEST(SimSensorConditions, KeysLoadPerMotorAndRejectOutOfRange) {
  const SimConfig c = LoadSimConfigFromString(
      "sensors:\n  noise_scale:\n    encoder: 2.0\n  gyro_bias_radps: 0.02\n"
      "  torque_offset_nm: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]\n"
      "  torque_constant_error: [0.1, -0.1, 0, 0, 0, 0, 0, 0.05]\n",
      "inline");
  EXPECT_EQ(c.noise.encoder_scale, 2.0);
  EXPECT_EQ(c.noise.gyro_bias_radps, 0.02);
  for (double v : c.noise.torque_offset_nm) EXPECT_EQ(v, 0.2);
  EXPECT_EQ(c.noise.torque_constant_error[1], -0.1);
  EXPECT_EQ(c.noise.torque_constant_error[7], 0.05);
  try {
    LoadSimConfigFromString("sensors:\n  noise_scale:\n    torque: -1\n", "inline");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.noise_scale.torque"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadSimConfigFromString(
                   "sensors:\n  torque_constant_error: [0.9, 0, 0, 0, 0, 0, 0, 0]\n", "inline"),
               ConfigError);
}

TEST(SimSensorConditions, BiasesOffsetAndTorqueConstantErrorAreWhatTheSensorsReport) {
  SimConfig ideal = Config();
  ideal.noise.gyro_sigma = ideal.noise.accel_sigma = ideal.noise.attitude_sigma = 0.0;
  ideal.noise.encoder_sigma = ideal.noise.torque_sigma = 0.0;
  SimConfig cond = ideal;
  cond.noise.gyro_bias_radps = 0.02;
  cond.noise.accel_bias_mps2 = -0.1;
  for (int m = 0; m < kNumMotors; ++m) {
    cond.noise.torque_offset_nm[m] = 0.2;
    cond.noise.torque_constant_error[m] = m % 2 ? -0.1 : 0.1;
  }
  const SensorSample a = LastSample(ideal), b = LastSample(cond);
  for (int m = 0; m < kNumMotors; ++m) {
    EXPECT_NEAR(b.motor_torque_nm[m], (m % 2 ? 0.9 : 1.1) * a.motor_torque_nm[m] + 0.2, 1e-9);
    EXPECT_EQ(b.motor_angle_rad[m], a.motor_angle_rad[m]);  // the physics is the same
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.gyro_B[i], a.gyro_B[i] + 0.02, 1e-12);
    EXPECT_NEAR(b.accel_B[i], a.accel_B[i] - 0.1, 1e-9);
  }
}

TEST(SimSensorConditions, NoiseScaleScalesTheSameDrawsPerSensor) {
  SimConfig ideal = Config();
  ideal.noise.gyro_sigma = ideal.noise.accel_sigma = ideal.noise.attitude_sigma = 0.0;
  ideal.noise.encoder_sigma = ideal.noise.torque_sigma = 0.0;
  const SensorSample s0 = LastSample(ideal);
  SimConfig one = Config(), two = Config();
  two.noise.encoder_scale = 2.0;
  two.noise.gyro_scale = 3.0;
  const SensorSample s1 = LastSample(one), s2 = LastSample(two);
  for (int m = 0; m < kNumMotors; ++m) {
    EXPECT_NEAR(s2.motor_angle_rad[m] - s0.motor_angle_rad[m],
                2.0 * (s1.motor_angle_rad[m] - s0.motor_angle_rad[m]), 1e-12);
    EXPECT_EQ(s2.motor_torque_nm[m], s1.motor_torque_nm[m]);  // torque scale left at 1
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(s2.gyro_B[i] - s0.gyro_B[i], 3.0 * (s1.gyro_B[i] - s0.gyro_B[i]), 1e-12);
}

}  // namespace
}  // namespace legwheel::sim
