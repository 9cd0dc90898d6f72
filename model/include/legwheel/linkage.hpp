// Forward kinematics of the 11-bar leg-wheel linkage (leg_geometry.md, paper Sec. II-A).
// Points are 2-D in the hip frame's x-z plane: (x, z), x forward, z up, metres.
#pragma once

#include <Eigen/Core>
#include <array>

#include "legwheel/robot_description.hpp"

namespace legwheel {

using Vec2 = Eigen::Vector2d;  ///< (x, z) in a leg plane
using Mat2 = Eigen::Matrix2d;

enum class Side : int { kR = 0, kL = 1 };  ///< "+" side (phi_R) and its mirror

/// Joint points of one side of the linkage.
struct SidePoints {
  Vec2 A, B, C, D, E, F, G, H, U, L;
};

/// Joint points of both sides, hip frame. side[0] = R, side[1] = L. E and G are shared.
struct LegPoints {
  std::array<SidePoints, 2> side;
  const SidePoints& operator[](Side s) const { return side[static_cast<int>(s)]; }
};

/// Joint points at (theta, beta), hip frame, m. Needs theta in [theta0, ~170 deg].
LegPoints ComputeLegPoints(const LinkageGeometry& g, double theta_rad, double beta_rad);

/// Joint points at beta = 0 and their exact derivatives with respect to theta (forward-mode
/// differentiation of the closed-form construction, not finite differences).
struct LegPointsRate {
  LegPoints p;          ///< points at beta = 0, m
  LegPoints dp_dtheta;  ///< d(point)/d(theta), m/rad
};
LegPointsRate ComputeLegPointsRate(const LinkageGeometry& g, double theta_rad);

/// Rotation by beta in the leg plane (counter-clockwise in (x, z): -z turns toward +x).
inline Mat2 RotBeta(double beta_rad) {
  const double c = std::cos(beta_rad), s = std::sin(beta_rad);
  Mat2 m;
  m << c, -s, s, c;
  return m;
}

/// Motor angles <-> (theta, beta), paper eq. (1).
struct LegAngles {
  double theta_rad = 0.0;
  double beta_rad = 0.0;
};
struct MotorAngles {
  double phi_R_rad = 0.0;
  double phi_L_rad = 0.0;
};
inline LegAngles ToLegAngles(const MotorAngles& m, double theta0) {
  return {0.5 * (m.phi_R_rad - m.phi_L_rad) + theta0, 0.5 * (m.phi_R_rad + m.phi_L_rad)};
}
inline MotorAngles ToMotorAngles(const LegAngles& a, double theta0) {
  return {a.beta_rad + (a.theta_rad - theta0), a.beta_rad - (a.theta_rad - theta0)};
}
/// d(theta, beta)/d(phi_R, phi_L): rows (theta, beta), columns (phi_R, phi_L).
inline Mat2 LegAnglesJacobian() {
  Mat2 j;
  j << 0.5, -0.5, 0.5, 0.5;
  return j;
}
/// Motor torques -> generalized torques: tau_theta = tau_R - tau_L, tau_beta = tau_R + tau_L.
inline Vec2 MotorToLegTorques(double tau_R, double tau_L) { return {tau_R - tau_L, tau_R + tau_L}; }

}  // namespace legwheel
