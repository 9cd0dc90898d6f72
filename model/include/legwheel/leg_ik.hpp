// Inverse kinematics of one leg: the (theta, beta) that put the toe G, or a chosen tyre point
// P(segment, alpha), at a target in the hip frame.
#pragma once

#include "legwheel/rim.hpp"

namespace legwheel {

enum class IkStatus : int {
  kOk = 0,
  kTooFar,         ///< target beyond the reach of the point over [theta_min, theta_max]
  kTooClose,       ///< target nearer to O than the point can come
  kBetaOutOfRange  ///< a theta exists but the needed beta is outside [beta_min, beta_max]
};
const char* ToString(IkStatus s);

struct IkResult {
  IkStatus status = IkStatus::kOk;
  LegAngles angles;  ///< valid when status == kOk
  bool ok() const { return status == IkStatus::kOk; }
};

/// Toe centre G at p_target_H (x, z, hip frame, m). |OG| grows monotonically with theta, so
/// the solution is unique. Does not allocate.
IkResult SolveToeIk(const RobotDescription& robot, const Vec2& p_target_H);

/// Tyre point (segment, alpha) at p_target_H. |P| depends on theta only; when several thetas
/// fit, the one closest to theta_hint_rad is returned. Does not allocate.
IkResult SolveRimPointIk(const RobotDescription& robot, RimSegment segment, double alpha_rad,
                         const Vec2& p_target_H, double theta_hint_rad);

}  // namespace legwheel
