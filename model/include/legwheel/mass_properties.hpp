// Mass properties of one leg from its per-bar model (leg_geometry.md), and the 4th-order
// polynomial fits R_m(theta), I_c(theta) of paper eqs. (2)-(3), computed from the model.
#pragma once

#include <array>

#include "legwheel/linkage.hpp"

namespace legwheel {

enum class BarKind : int { kCrank, kAdeBar, kDcBar, kUpperRim, kLowerRim };
constexpr int kNumBars = 10;  ///< five per side

/// One bar's planar mass properties at beta = 0, hip frame.
struct BarMass {
  BarKind kind = BarKind::kCrank;
  Side side = Side::kR;
  double mass_kg = 0.0;
  Vec2 com_H;          ///< centre of mass (x, z), m
  Mat2 second_moment;  ///< sum m (p - com)(p - com)^T about the COM, in-plane, kg m^2
  /// Inertia about the lateral axis through the COM (kg m^2): the trace of second_moment.
  double Iyy() const { return second_moment.trace(); }
};

/// All ten bars at theta (beta = 0): slender rods O-B, A-E, D-C; rims as thin arcs.
std::array<BarMass, kNumBars> ComputeBarMasses(const RobotDescription& robot, double theta_rad);

/// Whole-leg mass properties at theta, beta = 0.
struct LegMassProperties {
  double mass_kg = 0.0;
  Vec2 com_H;        ///< leg COM, on the leg axis by symmetry (x = 0), m
  double R_m = 0.0;  ///< distance of the COM from O along the leg axis, signed toward the toe, m
  double I_c = 0.0;  ///< inertia about the lateral axis through the leg COM, kg m^2
};
LegMassProperties ComputeLegMassProperties(const RobotDescription& robot, double theta_rad);

/// Polynomial c0 + c1 t + ... + c4 t^4 in theta (rad).
struct Poly4 {
  std::array<double, 5> c{};
  double Eval(double t) const { return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4]))); }
  double Deriv(double t) const { return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * 4 * c[4])); }
  double Deriv2(double t) const { return 2 * c[2] + t * (6 * c[3] + t * 12 * c[4]); }
};

/// Least-squares fits of R_m and I_c over [theta_min, theta_max] of the robot, with the
/// largest deviation of each fit from the direct mass properties on a dense check grid.
struct MassFits {
  Poly4 R_m;                   ///< m
  Poly4 I_c;                   ///< kg m^2
  double R_m_max_error = 0.0;  ///< m
  double I_c_max_error = 0.0;  ///< kg m^2
};
/// Fits on `num_samples` evenly spaced thetas (>= 5) and checks on 4x as many.
MassFits FitMassProperties(const RobotDescription& robot, int num_samples = 144);

}  // namespace legwheel
