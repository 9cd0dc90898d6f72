// The transform scenario as a plan: wheel mode, a transformation into a legged gait while
// moving, the legged gait, a transformation back into wheel mode while moving off, wheel mode
// again (TransformParams in gait.hpp). The transformations move all four legs together: every
// leg keeps rolling on its rim while its linkage opens (or closes), so the contact runs over the
// rim segments one after the other and the body rises (or sinks) without a leg leaving the
// ground. Planned once at start-up; the 1 kHz path interpolates tables (no allocation).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "legwheel/gaits/command_source.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/gaits/gait_plan.hpp"

namespace legwheel::gaits {

/// One transformation: both legs' joint path on a uniform time grid from t_begin_s.
struct TransformPath {
  double t_begin_s = 0.0;
  double dt_s = 0.005;
  std::vector<LegAngles> angles;            ///< the same for every leg, rad
  std::vector<RimSegment> contact_segment;  ///< planned contact (lowest tyre point)
  double distance_m = 0.0;                  ///< body travel over the transformation, m
  double EndS() const { return t_begin_s + dt_s * static_cast<double>(angles.size() - 1); }
};

struct TransformPlan {
  Gait gait;                   ///< the transform gait file
  GaitPlan legged;             ///< the legged gait run in between (its time starts at t_legged_s)
  double theta0_rad = 0.0;     ///< from the robot description
  double rho_m = 0.0;          ///< wheel-mode rolling radius R + r, m
  double body_height_m = 0.0;  ///< at t = 0 (wheel mode)
  // Wheel mode before the first transformation: beta = -x(t) / rho with x from the speed
  // profile below; after the second: beta = beta_after0 - (distance since t_wheel_after_s) / rho.
  double t_slow_s = 0.0;         ///< wheel slows from speed_mps to transform.speed_mps from here
  double x_slow_m = 0.0;         ///< distance rolled at t_slow_s
  TransformPath open;            ///< wheel -> legs
  double t_legged_s = 0.0;       ///< legged gait time origin (= end of opening)
  double beta_offset_rad = 0.0;  ///< whole wheel turns before the opening (-2 pi k), added to
                                 ///< every later beta so the motor targets stay continuous
  TransformPath close;           ///< legs -> wheel
  double t_wheel_after_s = 0.0;
  double beta_after0_rad = 0.0;
  double end_time_s = 0.0;
  double mean_speed_mps = 0.0;       ///< planned distance / end_time_s
  std::vector<PhaseWindow> windows;  ///< the two transformations
};

/// Plans the scenario from the transform gait and the legged gait (loaded by the caller, with
/// the user's options applied). Throws ConfigError naming the file and key when infeasible.
TransformPlan MakeTransformPlan(const RobotDescription& robot, const Gait& transform,
                                const Gait& legged);

/// Planned (theta, beta) of `leg` at t_s. Does not allocate.
LegAngles TransformLegAngles(const TransformPlan& plan, int leg, double t_s);

/// Planned forward distance of the body at t_s in the wheel-mode parts, m (for tests).
double TransformWheelDistance(const TransformPlan& plan, double t_s);

}  // namespace legwheel::gaits
