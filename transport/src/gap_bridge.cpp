#include "legwheel/transport/gap_bridge.hpp"

#include <cmath>
#include <cstddef>

namespace legwheel::transport {
namespace {

template <class A>
void Lerp(const A& a, const A& b, double f, A* out) {
  for (size_t i = 0; i < a.size(); ++i) (*out)[i] = a[i] + f * (b[i] - a[i]);
}

}  // namespace

void InterpolateSample(const SensorSample& before, const SensorSample& after, double f,
                       SensorSample* out) {
  out->seq = before.seq + static_cast<uint64_t>(
                              std::floor(f * static_cast<double>(after.seq - before.seq) + 1e-9));
  out->stamp_s = before.stamp_s + f * (after.stamp_s - before.stamp_s);
  out->robot_id = after.robot_id;
  Lerp(before.motor_angle_rad, after.motor_angle_rad, f, &out->motor_angle_rad);
  Lerp(before.motor_torque_nm, after.motor_torque_nm, f, &out->motor_torque_nm);
  Lerp(before.gyro_B, after.gyro_B, f, &out->gyro_B);
  Lerp(before.accel_B, after.accel_B, f, &out->accel_B);
  // q and -q are the same attitude: interpolate toward the representative on the short arc.
  double dot = 0.0;
  for (size_t i = 0; i < 4; ++i) dot += before.q_WB[i] * after.q_WB[i];
  const double sign = dot < 0.0 ? -1.0 : 1.0;
  double norm2 = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    out->q_WB[i] = before.q_WB[i] + f * (sign * after.q_WB[i] - before.q_WB[i]);
    norm2 += out->q_WB[i] * out->q_WB[i];
  }
  const double norm = std::sqrt(norm2);
  if (norm > 0.0) {
    for (double& q : out->q_WB) q /= norm;
  } else {
    out->q_WB = after.q_WB;
  }
}

}  // namespace legwheel::transport
