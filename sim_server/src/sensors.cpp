// The robot's sensors: ideal readings, then the sensor conditions (see sensors.hpp).
#include "sensors.hpp"

namespace legwheel::sim {

SensorModel::SensorModel(const NoiseConfig& noise, double control_dt_s)
    : noise_(noise), control_dt_s_(control_dt_s) {
  rng_.seed(noise.seed);
}

void SensorModel::Sample(const RobotParts& parts, const MotorState& motors, const btVector3& g_W,
                         SensorSample* s) {
  ReadIdeal(parts, motors, g_W, s);
  ApplyConditions(s);
}

void SensorModel::ReadIdeal(const RobotParts& parts, const MotorState& motors, const btVector3& g_W,
                            SensorSample* s) const {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < 2; ++k) {
      double phi, phidot;
      ReadMotor(parts.legs[leg], k, &phi, &phidot);
      s->motor_angle_rad[2 * leg + k] = phi;
      s->motor_torque_nm[2 * leg + k] = motors.applied_nm[2 * leg + k];
    }
  }
  const btTransform X_WB = parts.body->getBaseWorldTransform();
  const btMatrix3x3& R_WB = X_WB.getBasis();
  const btVector3 w_B = R_WB.transpose() * parts.body->getBaseOmega();
  const btVector3 v_W = parts.body->getBaseVel();
  const btVector3 a_W = (v_W - v_prev_W_) / control_dt_s_;
  const btVector3 f_B = R_WB.transpose() * (a_W - g_W);
  for (int i = 0; i < 3; ++i) {
    s->gyro_B[i] = w_B[i];
    s->accel_B[i] = f_B[i];
  }
  const btQuaternion q = X_WB.getRotation();
  s->q_WB = {q.w(), q.x(), q.y(), q.z()};
}

void SensorModel::ApplyConditions(SensorSample* s) {
  const NoiseConfig& n = noise_;
  for (int m = 0; m < kNumMotors; ++m) {
    s->motor_angle_rad[m] += Noise(n.encoder_scale * n.encoder_sigma);
    // Torque feedback: torque-constant error and offset of this motor, then noise.
    s->motor_torque_nm[m] = (1.0 + n.torque_constant_error[m]) * s->motor_torque_nm[m] +
                            n.torque_offset_nm[m] + Noise(n.torque_scale * n.torque_sigma);
  }
  for (int i = 0; i < 3; ++i) {
    s->gyro_B[i] += n.gyro_bias_radps + Noise(n.gyro_scale * n.gyro_sigma);
    s->accel_B[i] += n.accel_bias_mps2 + Noise(n.accel_scale * n.accel_sigma);
  }
  // Attitude: the ideal attitude turned by a small random rotation in {B}.
  const double sa = n.attitude_scale * n.attitude_sigma;
  const btVector3 dth(Noise(sa), Noise(sa), Noise(sa));
  const double ang = dth.length();
  btQuaternion q(s->q_WB[1], s->q_WB[2], s->q_WB[3], s->q_WB[0]);
  if (ang > 0.0) q = q * btQuaternion(dth / ang, ang);
  q.normalize();
  s->q_WB = {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace legwheel::sim
