// Test helper: a deterministic 1 kHz trot-like sensor stream (diagonal legs in phase, 2 Hz,
// stance torques in stance), or the sensors.csv of a real recording if the environment variable
// LEGWHEEL_TEST_RECORDING names a recording folder (e.g. one made by `sim_server --scenario trot
// --record <dir>`).
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "legwheel/recording.hpp"
#include "legwheel/types.hpp"

namespace legwheel::test {

inline std::vector<SensorSample> MakeTrotSamples(int count, uint32_t robot_id = 0) {
  std::vector<SensorSample> out(count);
  const double theta0 = 17.0 * M_PI / 180.0, period_s = 0.5;
  for (int k = 0; k < count; ++k) {
    SensorSample& s = out[k];
    s.seq = static_cast<uint64_t>(k);
    s.stamp_s = 0.001 * k;
    s.robot_id = robot_id;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool pair_a = leg == kLF || leg == kRH;
      const double phase = 2.0 * M_PI * s.stamp_s / period_s + (pair_a ? 0.0 : M_PI);
      const bool stance = std::sin(phase) < 0.0;
      const double theta = 1.75 + (stance ? 0.0 : 0.25 * std::sin(phase));
      const double beta = 0.25 * std::cos(phase);
      s.motor_angle_rad[2 * leg] = beta + (theta - theta0) + 1e-4 * std::sin(0.37 * k + leg);
      s.motor_angle_rad[2 * leg + 1] = beta - (theta - theta0) + 1e-4 * std::cos(0.41 * k + leg);
      const double load = stance ? 6.0 * std::sin(-phase) : 0.3;
      s.motor_torque_nm[2 * leg] = load + 0.4 * std::cos(phase);
      s.motor_torque_nm[2 * leg + 1] = -load + 0.4 * std::cos(phase);
    }
    s.gyro_B = {0.02 * std::sin(0.013 * k), 0.05 * std::sin(4.0 * M_PI * s.stamp_s), 0.0};
    s.accel_B = {0.1 * std::cos(4.0 * M_PI * s.stamp_s), 0.0,
                 9.81 + 0.5 * std::sin(4.0 * M_PI * s.stamp_s)};
    const double pitch = 0.01 * std::sin(4.0 * M_PI * s.stamp_s);
    s.q_WB = {std::cos(0.5 * pitch), 0.0, std::sin(0.5 * pitch), 0.0};
  }
  return out;
}

/// The recording in folder `dir` if not empty, else the one named by LEGWHEEL_TEST_RECORDING
/// (first `count` samples), else MakeTrotSamples.
inline std::vector<SensorSample> TrotSamplesOrRecording(int count, std::string* source,
                                                        std::string dir_arg = "") {
  const char* env = std::getenv("LEGWHEEL_TEST_RECORDING");
  const std::string dir = !dir_arg.empty() ? dir_arg : (env != nullptr ? env : "");
  if (!dir.empty()) {
    std::vector<SensorSample> rec = ReadCsv<SensorSample>(dir + "/" + kSensorsCsv);
    if (static_cast<int>(rec.size()) > count) rec.resize(count);
    *source = dir + "/" + kSensorsCsv;
    return rec;
  }
  *source = "synthetic trot";
  return MakeTrotSamples(count);
}

}  // namespace legwheel::test
