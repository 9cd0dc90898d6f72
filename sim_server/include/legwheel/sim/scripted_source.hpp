// A scripted trajectory as a CommandSource: leg angles (theta, beta) as a function of time,
// turned into motor position targets by paper eq. (1). For tests, benchmarks and demos.
#pragma once

#include <array>
#include <functional>
#include <string>

#include "legwheel/gaits/command_source.hpp"

namespace legwheel::sim {

/// Leg angles of all four legs at time t (s). Must not allocate.
using LegTrajectory = std::function<void(double t_s, std::array<LegAngles, kNumLegs>* legs)>;

class ScriptedSource final : public gaits::CommandSource {
 public:
  /// `initial` is where the robot is spawned; `trajectory` gives the targets from t = 0 on.
  ScriptedSource(std::string name, const RobotDescription& robot, const gaits::InitialPose& initial,
                 LegTrajectory trajectory, double commanded_speed_mps = 0.0)
      : name_(std::move(name)),
        theta0_(robot.linkage.theta0),
        initial_(initial),
        trajectory_(std::move(trajectory)),
        speed_(commanded_speed_mps) {}
  const std::string& Name() const override { return name_; }
  gaits::InitialPose Initial() const override { return initial_; }
  void Command(double t_s, const SensorSample&, MotorCommand* out) override {
    trajectory_(t_s, &legs_);
    for (int i = 0; i < kNumLegs; ++i) {
      const MotorAngles m = ToMotorAngles(legs_[i], theta0_);
      out->motor_angle_rad[2 * i] = m.phi_R_rad;
      out->motor_angle_rad[2 * i + 1] = m.phi_L_rad;
    }
  }
  double CommandedSpeed() const override { return speed_; }

 private:
  std::string name_;
  double theta0_;
  gaits::InitialPose initial_;
  LegTrajectory trajectory_;
  double speed_;
  std::array<LegAngles, kNumLegs> legs_{};
};

}  // namespace legwheel::sim
