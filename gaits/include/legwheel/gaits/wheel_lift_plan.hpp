// The wheel-lift scenario as a plan (LiftParams in gait.hpp): roll in wheel mode, stop after
// whole wheel turns (every leg back at beta = 0 mod 2 pi, toe down), open and tilt the three
// other legs so the body rises by lift.height_m with the COM inside their support triangle, so
// that the lifted leg's wheel leaves the ground; hold, put it down (the reverse), roll on.
// Planned once at start-up; the 1 kHz path evaluates closed-form profiles (no allocation).
#pragma once

#include <array>
#include <vector>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/linkage.hpp"

namespace legwheel::gaits {

struct WheelLiftPlan {
  Gait gait;
  double theta0_rad = 0.0;     ///< from the robot description
  double rho_m = 0.0;          ///< wheel-mode rolling radius R + r, m
  double body_height_m = 0.0;  ///< at t = 0 (wheel mode)
  double t_roll_s = 0.0;       ///< rolling starts (start.delay_s)
  double cruise_s = 0.0;       ///< time at full speed before the stop
  double t_stop_s = 0.0;       ///< standing still from here
  double x_stop_m = 0.0;       ///< distance rolled at the stop (whole wheel turns)
  double t_open_s = 0.0;       ///< the other legs start opening
  double t_close_s = 0.0;      ///< they start closing
  double t_down_s = 0.0;       ///< back in wheel mode, standing
  double t_roll_on_s = 0.0;    ///< rolling on from here
  double end_time_s = 0.0;
  /// Joint angles of every leg while lifted (rad, relative to beta at the stop; the lifted leg
  /// keeps its wheel pose).
  std::array<LegAngles, kNumLegs> lifted_pose{};
  std::vector<PhaseWindow> windows;  ///< "lift": opening start to closing end
};

/// Plans the scenario. Throws ConfigError naming the file and key when infeasible.
WheelLiftPlan MakeWheelLiftPlan(const RobotDescription& robot, const Gait& gait);

/// Planned (theta, beta) of `leg` at t_s. Does not allocate.
LegAngles WheelLiftLegAngles(const WheelLiftPlan& plan, int leg, double t_s);

/// Planned stance: false for the lifted leg from the middle of the opening to the middle of
/// the closing.
bool WheelLiftPlannedStance(const WheelLiftPlan& plan, int leg, double t_s);

}  // namespace legwheel::gaits
