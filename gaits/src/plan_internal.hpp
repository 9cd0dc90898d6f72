// Internal helpers shared by the planners (not installed, not public API).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "legwheel/gaits/gait_plan.hpp"

namespace legwheel::gaits {

/// Smooth step 3u^2 - 2u^3 of u clamped to [0, 1] (C1, zero slope at both ends).
inline double SmoothStep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/// Ground force on a leg in its hip frame (x, z), N, from its leg torques tau_leg (theta, beta
/// rows, N m) by the static balance tau + J^T F = 0 at a rim point with Jacobian J_eta:
/// F = -J^-T tau = -adj(J)^T tau / det(J). Returns false (f_H untouched) when J is singular.
inline bool StaticGroundForceH(const Mat2& J_eta, const Vec2& tau_leg, Vec2* f_H) {
  const Mat2& J = J_eta;
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
  if (std::abs(det) < 1e-6) return false;
  *f_H = -Vec2(J(1, 1) * tau_leg(0) - J(1, 0) * tau_leg(1),
               -J(0, 1) * tau_leg(0) + J(0, 0) * tau_leg(1)) /
         det;
  return true;
}

/// Throws ConfigError naming the gait's source, the gait, the parameter and the reason.
[[noreturn]] void PlanFail(const Gait& g, const std::string& field, const std::string& what);

/// Plans the stair climb into plan->timeline (see climb_plan.cpp).
void PlanClimb(const RobotDescription& robot, GaitPlan* plan);

/// Plans the rim-on-edge stair climb (climb.rim_on_edge) into plan->timeline: the
/// stop-and-shift sequence of rim_climb_plan.cpp.
void PlanRimClimb(const RobotDescription& robot, GaitPlan* plan);

/// Newton in (theta, beta) from *angles so that tyre point (segment, alpha) lies at p_target_H
/// (hip frame, m). Writes the solution and returns true when it converged within the linkage's
/// range (rim_on_edge.cpp).
bool TrackRimPoint(const RobotDescription& robot, RimSegment segment, double alpha_rad,
                   const Vec2& p_target_H, LegAngles* angles);

/// Signed clearance of a world point (x, z) from the stair, m: > 0 in free space, inside a step
/// minus the distance to the nearer free surface (the tread above or the riser face).
double StairClearance(const StairGeometry& stairs, const Vec2& p_W);

/// Smallest StairClearance over the outline of every segment of a leg at `angles` whose hip is
/// at p_WoH_W with the body pitched by pitch_rad, ignoring points within exclude_radius_m of
/// p_exclude_W (the planned contact), m.
double LegStairClearance(const RobotDescription& robot, const StairGeometry& stairs,
                         const LegAngles& angles, const Vec2& p_WoH_W, double pitch_rad,
                         const Vec2& p_exclude_W, double exclude_radius_m);

}  // namespace legwheel::gaits
