// ValidateSample (sample_validation.hpp).
#include "legwheel/sample_validation.hpp"

#include <cmath>

namespace legwheel {
namespace {

// First element of `values` that is not finite or beyond +-limit; true if one was found.
template <size_t N>
bool CheckArray(const std::array<double, N>& values, double limit, const char* field,
                SampleCheck* check) {
  for (size_t i = 0; i < N; ++i) {
    const double v = values[i];
    if (!std::isfinite(v) || std::fabs(v) > limit) {
      *check = SampleCheck{false, field, static_cast<int>(i), v,
                           std::isfinite(v) ? "out of range" : "not finite"};
      return true;
    }
  }
  return false;
}

}  // namespace

SampleCheck ValidateSample(const SensorSample& s, const SampleLimits& limits) {
  SampleCheck check;
  if (!std::isfinite(s.stamp_s) || s.stamp_s < 0.0) {
    return SampleCheck{false, "stamp_s", -1, s.stamp_s,
                       std::isfinite(s.stamp_s) ? "out of range" : "not finite"};
  }
  if (CheckArray(s.motor_angle_rad, limits.max_abs_angle_rad, "motor_angle_rad", &check) ||
      CheckArray(s.motor_torque_nm, limits.max_abs_torque_nm, "motor_torque_nm", &check) ||
      CheckArray(s.gyro_B, limits.max_abs_gyro_radps, "gyro_B", &check) ||
      CheckArray(s.accel_B, limits.max_abs_accel_mps2, "accel_B", &check) ||
      CheckArray(s.q_WB, 1.0 + limits.max_quat_norm_error, "q_WB", &check)) {
    return check;
  }
  const double norm = std::sqrt(s.q_WB[0] * s.q_WB[0] + s.q_WB[1] * s.q_WB[1] +
                                s.q_WB[2] * s.q_WB[2] + s.q_WB[3] * s.q_WB[3]);
  if (std::fabs(norm - 1.0) > limits.max_quat_norm_error) {
    return SampleCheck{false, "q_WB", -1, norm, "norm out of range"};
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double theta =
        0.5 * (s.motor_angle_rad[2 * leg] - s.motor_angle_rad[2 * leg + 1]) + limits.theta0_rad;
    if (theta < limits.theta_min_rad || theta > limits.theta_max_rad) {
      return SampleCheck{false, "theta", leg, theta, "out of range"};
    }
  }
  return check;
}

}  // namespace legwheel
