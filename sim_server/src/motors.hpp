// Internal: the leg motors. Torque-controlled, each tracks its position target with a PID run
// at every physics step (as the drives do on the robot), the torque clamped to the motor's
// limit. A tick's targets come from its command, theta held inside the stops (and, with the
// mechanical stop simulated, pressed against theta_min in wheel mode).
#pragma once

#include <array>

#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"
#include "legwheel/types.hpp"
#include "robot_parts.hpp"

namespace legwheel::sim {

struct MotorState {
  std::array<double, kNumMotors> integral{};    // PID integral of the angle error, rad s
  std::array<double, kNumMotors> applied_nm{};  // torque of the last physics step, N m
  std::array<double, kNumMotors> target_rad{};  // position targets, rad
  bool enabled = true;                          // false: zero torque, no PID state update
};

/// Targets of one tick from command.motor_angle_rad, theta limited to the stops.
void SetMotorTargets(const RobotDescription& robot, const MotorConfig& config,
                     const MotorCommand& command, MotorState* motors);
/// One PID update of every motor (dt: physics step, s) and its torque applied to the crank
/// joint, less the joint friction of config (motors->applied_nm keeps the motor's torque, the
/// torque sensors' reading). No allocation.
void ApplyMotorTorques(const RobotDescription& robot, const MotorConfig& config, double dt,
                       const RobotParts& parts, MotorState* motors);

}  // namespace legwheel::sim
