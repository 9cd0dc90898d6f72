// The robot description: every number about the robot's body, linkage, masses and limits,
// loaded once from one YAML file (config/robot.yaml) and never mutated. All angles in radians.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "legwheel/types.hpp"

namespace legwheel {

/// Linkage constants (leg_geometry.md). Lengths in m, angles in rad. Derived lengths are
/// computed by MakeLinkageGeometry, never read from the file.
struct LinkageGeometry {
  double R = 0.1;           ///< rim pitch radius
  double r = 0.019;         ///< tyre thickness: contact surface at R + r from a rim centre
  double theta0 = 0.0;      ///< wheel-mode half-opening (17 deg)
  double arc_HF = 0.0;      ///< upper-rim arc H..F (130 deg)
  double arc_BC = 0.0;      ///< arc B..C (101 deg)
  double rim_width = 0.03;  ///< tyre width along y (simulation only)
  // Derived bar lengths and fixed angles.
  double l1 = 0, l3 = 0, l4 = 0, l5 = 0, l6 = 0, l7 = 0, l8 = 0, l_AE = 0, l_BF = 0;
  double angle_UBC = 0, angle_LFG = 0, angle_BCF = 0;
};

/// Builds the derived lengths from R, the two arcs, theta0 and the ratios l1/R, l4/R, l5/R, l6/R.
LinkageGeometry MakeLinkageGeometry(double R, double r, double theta0, double arc_HF, double arc_BC,
                                    double l1_over_R, double l4_over_R, double l5_over_R,
                                    double l6_over_R, double rim_width);

/// Masses of the bars of one side of a leg (the other side mirrors it), kg.
struct LegMassModel {
  double crank = 0.04;      ///< O-A-B
  double ade_bar = 0.03;    ///< A-D-E
  double dc_bar = 0.04;     ///< D-C
  double upper_rim = 0.17;  ///< arc H..F about U
  double lower_rim = 0.06;  ///< arc F..G about L
  double Total() const { return 2.0 * (crank + ade_bar + dc_bar + upper_rim + lower_rim); }
};

struct BodyModel {
  double mass_kg = 19.0;
  Eigen::Vector3d size_m{0.62, 0.33, 0.17};  ///< box x, y, z
  /// Inertia of a solid box of that size about its COM, in {B}, kg m^2.
  Eigen::Vector3d BoxInertia() const;
};

struct MotorLimits {
  double torque_limit_nm = 35.0;    ///< per motor
  double speed_limit_radps = 30.0;  ///< per motor, for command validation
};

struct RobotDescription {
  LinkageGeometry linkage;
  LegMassModel leg_mass;
  BodyModel body;
  std::array<Eigen::Vector3d, kNumLegs> p_BoH_B;  ///< hip O_i from the body COM, in {B}, m
  double theta_min = 0, theta_max = 0;            ///< linkage limits, rad (17..160 deg)
  double beta_min = 0, beta_max = 0;              ///< leg rotation limits, rad
  MotorLimits motor;
  double gravity_mps2 = 9.81;

  double LegMass() const { return leg_mass.Total(); }
  double TotalMass() const { return body.mass_kg + kNumLegs * LegMass(); }
};

/// Loads and validates a robot description. Throws ConfigError naming the key, value and
/// allowed range on any missing, malformed or inconsistent value (e.g. theta limits reversed).
RobotDescription LoadRobotDescription(const std::string& path);
/// Same, from YAML text (tests); `source` names it in errors.
RobotDescription LoadRobotDescriptionFromString(const std::string& yaml, const std::string& source);

/// Path of a shipped config file: in $LEGWHEEL_CONFIG_DIR if set, else in the installed
/// <prefix>/share/legwheel/config next to this executable, else in the source tree's config/.
std::string DefaultConfigPath(const std::string& file_name);

}  // namespace legwheel
