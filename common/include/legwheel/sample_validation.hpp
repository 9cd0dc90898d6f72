// Plausibility check of one SensorSample: NaN, infinite and out-of-range fields. The one rule
// shared by the transport (a rejected sample never reaches the estimator service) and the
// estimator (Step flags it kEstimateBadInput and keeps its state). Pure, allocation-free.
#pragma once

#include <limits>

#include "legwheel/types.hpp"

namespace legwheel {

/// Physical limits of a plausible sample. Each array field must be finite and within +-its
/// bound; q_WB's norm within max_quat_norm_error of 1; stamp_s finite and >= 0.
struct SampleLimits {
  /// Encoder angles, rad. Large: in wheel mode both motors of a leg turn continuously (2.5
  /// rad/s in the 0.3 m/s wheel scenario, so a 100 rad bound would be reached after 40 s).
  double max_abs_angle_rad = 1.0e4;
  double max_abs_torque_nm = 100.0;   ///< torque feedback, N m
  double max_abs_gyro_radps = 50.0;   ///< gyro, rad/s
  double max_abs_accel_mps2 = 300.0;  ///< accelerometer (specific force), m/s^2
  double max_quat_norm_error = 0.1;   ///< | |q_WB| - 1 | allowed
  /// Leg angle of every leg, theta = (phi_R - phi_L) / 2 + theta0_rad (paper eq. 1), must lie
  /// in [theta_min_rad, theta_max_rad], rad. The defaults accept any theta; the estimator
  /// sets them from the robot's joint limits (Estimator::sample_limits).
  double theta0_rad = 0.0;
  double theta_min_rad = -std::numeric_limits<double>::infinity();
  double theta_max_rad = std::numeric_limits<double>::infinity();
};

/// Result of ValidateSample: ok, or the first offending field (a static string) and value.
struct SampleCheck {
  bool ok = true;
  const char* field = "";   ///< e.g. "motor_torque_nm", "stamp_s", "theta" (index = leg)
  int index = -1;           ///< array index inside the field, -1 for scalars
  double value = 0.0;       ///< offending value (the norm for q_WB, theta in rad for "theta")
  const char* reason = "";  ///< "not finite", "out of range" or "norm out of range"
};

/// Checks every field of `sample` against `limits`, in the order stamp_s, motor_angle_rad,
/// motor_torque_nm, gyro_B, accel_B, q_WB (components, then norm), theta; returns the first
/// failure. Never allocates.
SampleCheck ValidateSample(const SensorSample& sample, const SampleLimits& limits);

}  // namespace legwheel
