// AttitudeFilter (attitude_filter.hpp).
#include "attitude_filter.hpp"

#include <algorithm>
#include <cmath>

#include "legwheel/estimator/dynamics.hpp"

namespace legwheel {

void AttitudeFilter::Update(const std::array<double, 4>& q_WB,
                            const std::array<double, 3>& gyro_B) {
  const double qw = q_WB[0], qx = q_WB[1], qy = q_WB[2], qz = q_WB[3];
  const double qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  const double w = qw / qn, x = qx / qn, y = qy / qn, z = qz / qn;
  const double roll_meas = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double sp = std::max(-1.0, std::min(1.0, 2.0 * (w * y - z * x)));
  const double pitch_meas = std::asin(sp);
  const Eigen::Vector3d w_B(gyro_B[0], gyro_B[1], gyro_B[2]);
  if (!initialised_) {
    roll_ = roll_meas;
    pitch_ = pitch_meas;
    initialised_ = true;
  } else {
    const Eigen::Vector2d rates = EulerRatesFromGyro(roll_, pitch_, w_B);
    const double r_pred = roll_ + dt_ * rates.x(), p_pred = pitch_ + dt_ * rates.y();
    roll_ = r_pred + k_ * std::remainder(roll_meas - r_pred, 2.0 * M_PI);
    pitch_ = p_pred + k_ * (pitch_meas - p_pred);
  }
  euler_rates_ = EulerRatesFromGyro(roll_, pitch_, w_B);
}

}  // namespace legwheel
