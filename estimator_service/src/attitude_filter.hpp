// Attitude stage of the estimator (internal): roll and pitch of {B} in {W} from the IMU's
// attitude and gyro, and their Euler rates.
#pragma once

#include <Eigen/Core>
#include <array>

namespace legwheel {

/// Complementary filter: roll/pitch from q_WB (ZYX Euler angles, yaw dropped), the gyro's
/// Euler rates integrated and pulled toward that measurement with time constant tau
/// (k = dt / (tau + dt); tau = 0 uses the measurement directly). No allocation.
class AttitudeFilter {
 public:
  /// time_constant_s >= 0 (tau), dt_s > 0 (sample period).
  AttitudeFilter(double time_constant_s, double dt_s)
      : dt_(dt_s), k_(dt_s / (time_constant_s + dt_s)) {}
  /// The next Update starts from the measured attitude.
  void Reset() { initialised_ = false; }
  /// One sample. Reads q_WB (w, x, y, z; any norm > 0) and gyro_B (body rates in {B}, rad/s);
  /// writes roll_rad, pitch_rad (filtered, rad) and euler_rates (d/dt of roll, pitch, rad/s,
  /// from the gyro at the filtered attitude).
  void Update(const std::array<double, 4>& q_WB, const std::array<double, 3>& gyro_B);

  double roll_rad() const { return roll_; }
  double pitch_rad() const { return pitch_; }
  const Eigen::Vector2d& euler_rates() const { return euler_rates_; }

 private:
  double dt_ = 0.001, k_ = 1.0;
  bool initialised_ = false;
  double roll_ = 0.0, pitch_ = 0.0;
  Eigen::Vector2d euler_rates_ = Eigen::Vector2d::Zero();
};

}  // namespace legwheel
