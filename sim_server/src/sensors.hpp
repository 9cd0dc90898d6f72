// Internal: the robot's sensors at the end of a tick, as its drivers would publish them: motor
// encoders and torques, and the IMU (gyro in {B}, accelerometer as the specific force in {B}
// from the body's velocity change over the tick, attitude). A sample is made in two stages:
// the ideal readings (exact, from the simulation's state), then the sensor conditions applied
// to them channel by channel (now: the zero-mean Gaussian noise of config.noise, paper Table
// III, from one seeded generator). Another condition (a noise scale, a bias, a scale error)
// belongs in ApplyConditions; it must keep the order of the generator's draws (per motor:
// encoder, torque; per axis: gyro, accel; then attitude) or every seeded recording changes.
#pragma once

#include <random>

#include "legwheel/sim/sim_config.hpp"
#include "legwheel/types.hpp"
#include "motors.hpp"
#include "robot_parts.hpp"

namespace legwheel::sim {

class SensorModel {
 public:
  /// control_dt_s: the tick the accelerometer differentiates over, s.
  SensorModel(const NoiseConfig& noise, double control_dt_s);

  /// Start of a tick: remembers the body velocity v_WB_W, m/s.
  void BeginTick(const btVector3& v_WB_W) { v_prev_W_ = v_WB_W; }
  /// Writes every reading of `s` (not its stamp or seq) at the end of a tick; g_W: gravity in
  /// {W}, m/s^2. No allocation.
  void Sample(const RobotParts& parts, const MotorState& motors, const btVector3& g_W,
              SensorSample* s);

 private:
  void ReadIdeal(const RobotParts& parts, const MotorState& motors, const btVector3& g_W,
                 SensorSample* s) const;
  void ApplyConditions(SensorSample* s);
  double Noise(double sigma) { return sigma > 0.0 ? sigma * unit_(rng_) : 0.0; }

  NoiseConfig noise_;
  double control_dt_s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  btVector3 v_prev_W_{0, 0, 0};  // body velocity at the start of the tick, m/s
};

}  // namespace legwheel::sim
