// Roll, pitch and yaw of an attitude quaternion: the one conversion used by the gaits' feedback
// and the simulator's run summary.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace legwheel {

/// Roll and pitch (rad) of an attitude quaternion q_WB (w, x, y, z, unit), Z-Y-X Euler angles:
/// pitch > 0 nose down, roll > 0 left side up. No allocation.
inline void RollPitchOf(const std::array<double, 4>& q_WB, double* roll_rad, double* pitch_rad) {
  const double w = q_WB[0], x = q_WB[1], y = q_WB[2], z = q_WB[3];
  *roll_rad = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  *pitch_rad = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
}

/// Yaw (rad, (-pi, pi], > 0 turned left) of an attitude quaternion q_WB (w, x, y, z, unit), the
/// Z angle of the same Z-Y-X Euler angles. No allocation.
inline double YawOf(const std::array<double, 4>& q_WB) {
  const double w = q_WB[0], x = q_WB[1], y = q_WB[2], z = q_WB[3];
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace legwheel
