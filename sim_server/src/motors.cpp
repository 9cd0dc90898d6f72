// The leg motors: targets from the command, the position PID and the applied torques (see
// motors.hpp).
#include "motors.hpp"

#include <algorithm>
#include <cmath>

namespace legwheel::sim {

void SetMotorTargets(const RobotDescription& robot, const MotorConfig& config,
                     const MotorCommand& command, MotorState* motors) {
  const LinkageGeometry& g = robot.linkage;
  // Targets, with theta held just above the mechanical stop (wheel mode) and below the max.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegAngles a = ToLegAngles(
        {command.motor_angle_rad[2 * leg], command.motor_angle_rad[2 * leg + 1]}, g.theta0);
    a.theta_rad =
        std::clamp(a.theta_rad, robot.theta_min + config.theta_stop_margin_rad, robot.theta_max);
    // Wheel mode against the hard stop: the motors press the cranks together with a preload
    // (the PID target lies below the stop), so the opening loads of rolling cannot lift the
    // linkage off it and the four rims stay on one circle.
    if (config.mechanical_stop && a.theta_rad <= robot.theta_min + 1e-9) {
      a.theta_rad = robot.theta_min - config.theta_stop_preload_rad;
    }
    const MotorAngles m = ToMotorAngles(a, g.theta0);
    motors->target_rad[2 * leg] = m.phi_R_rad;
    motors->target_rad[2 * leg + 1] = m.phi_L_rad;
  }
}

void ApplyMotorTorques(const RobotDescription& robot, const MotorConfig& config, double dt,
                       const RobotParts& parts, MotorState* motors) {
  const MotorConfig& mc = config;
  const double limit = robot.motor.torque_limit_nm;
  const bool has_friction = mc.joint_coulomb_nm > 0.0 || mc.joint_viscous_nms > 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < 2; ++k) {
      const int m = 2 * leg + k;
      double tau = 0.0, friction = 0.0;
      double phi, phidot;
      ReadMotor(parts.legs[leg], k, &phi, &phidot);
      if (has_friction) {
        friction = mc.joint_coulomb_nm * std::tanh(phidot / mc.joint_coulomb_smoothing_radps) +
                   mc.joint_viscous_nms * phidot;
      }
      if (motors->enabled) {
        const double e = motors->target_rad[m] - phi;
        if (mc.ki > 0.0) {
          motors->integral[m] += e * dt;
          const double cap = mc.integral_limit_nm / mc.ki;
          motors->integral[m] = std::clamp(motors->integral[m], -cap, cap);
        }
        tau = std::clamp(mc.kp * e + mc.ki * motors->integral[m] - mc.kd * phidot, -limit, limit);
      }
      motors->applied_nm[m] = tau;  // what the torque sensor reads (the motor's torque)
      parts.legs[leg].mb->addJointTorque(k == 0 ? kCrankR : kCrankL, tau - friction);
    }
  }
}

}  // namespace legwheel::sim
