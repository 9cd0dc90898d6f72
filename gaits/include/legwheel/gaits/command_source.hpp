// Where the simulator's motor position commands come from: a fixed pose, a scripted trajectory
// or a gait. The simulator owns one CommandSource and asks it once per 1 kHz control tick.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "legwheel/linkage.hpp"
#include "legwheel/types.hpp"

namespace legwheel::gaits {

/// Pose in which the simulator builds the robot at t = 0.
struct InitialPose {
  std::array<LegAngles, kNumLegs> legs;  ///< (theta, beta) per leg, rad
  double body_height_m = 0.3;            ///< body COM height above the flat ground, m
};

/// A named time window of a run (e.g. a transformation), sim time, s.
struct PhaseWindow {
  std::string name;
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
};

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  /// Scenario name ("stand", "walk", ...).
  virtual const std::string& Name() const = 0;
  /// Leg angles and body height at which the robot is spawned.
  virtual InitialPose Initial() const = 0;
  /// Writes the motor position targets for sim time t_s (s) into out->motor_angle_rad (seq and
  /// stamp are the caller's). `latest` is the newest sensor sample, for sources that use
  /// feedback. Called at 1 kHz: must not allocate.
  virtual void Command(double t_s, const SensorSample& latest, MotorCommand* out) = 0;
  /// True once the scenario has reached its end (e.g. the climb is on the top step).
  virtual bool Done(double /*t_s*/) const { return false; }
  /// Forward speed the scenario commands, m/s (0 for static poses), for the run summary.
  virtual double CommandedSpeed() const { return 0.0; }
  /// Planned stance of `leg` at t_s (true for static poses and wheel mode).
  virtual bool PlannedStance(int /*leg*/, double /*t_s*/) const { return true; }
  /// True while `leg` is in planned stance but still being lowered onto the ground (a gait's soft
  /// loading, ToeSwingProfile::touchdown_height_m): the plan leaves open whether it touches yet.
  virtual bool PlannedLoading(int /*leg*/, double /*t_s*/) const { return false; }
  /// Time windows the run summary marks (e.g. the transformations); none by default.
  virtual std::vector<PhaseWindow> Windows() const { return {}; }
};

/// Values a user can change without recompiling; NaN keeps the gait file's value.
struct GaitOptions {
  static constexpr double kKeep = std::numeric_limits<double>::quiet_NaN();
  double speed_mps = kKeep;        ///< forward speed
  double stand_height_m = kKeep;   ///< hip height above the ground in stance
  double swing_height_m = kKeep;   ///< toe clearance in swing
  double stair_height_m = kKeep;   ///< climb: step rise
  double stair_depth_m = kKeep;    ///< climb: step run
  double stair_start_x_m = kKeep;  ///< climb: x of the first riser in the world frame
  std::string gait_dir;            ///< folder of gait files; empty: the shipped gaits/data
};

/// Makes the command source of a scenario. "stand" holds the default standing pose; the gait
/// scenarios (walk, hybrid, trot, climb, climb_toe, wheel, transform, ...) come from gait files.
/// Throws ConfigError naming the scenario when it is unknown, or the file and key when a gait file
/// is bad.
std::unique_ptr<CommandSource> CreateCommandSource(const std::string& scenario,
                                                   const RobotDescription& robot,
                                                   const GaitOptions& options = {});

/// Scenario names CreateCommandSource accepts.
std::vector<const char*> ScenarioNames();

}  // namespace legwheel::gaits
