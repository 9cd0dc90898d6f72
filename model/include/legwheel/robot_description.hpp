// The robot description: every number about the robot's body, linkage, masses and limits,
// loaded once from one YAML file (config/robot.yaml) and never mutated. All angles in radians.
// The member initialisers are the shipped robot.yaml (checked by a test); VisitRobotDescription
// is the one place each key, range, unit and meaning is written. Every key is required.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "legwheel/config_schema.hpp"
#include "legwheel/types.hpp"
#include "legwheel/units.hpp"

namespace legwheel {

/// Linkage constants (leg_geometry.md). Lengths in m, angles in rad. Derived lengths are
/// computed by MakeLinkageGeometry, never read from the file (a default-constructed geometry
/// has the shipped inputs and zero derived values: build it with MakeLinkageGeometry).
struct LinkageGeometry {
  double R = 0.1;                   ///< rim pitch radius
  double r = 0.019;                 ///< tyre thickness: contact surface at R + r from a rim centre
  double theta0 = DegToRad(17.0);   ///< wheel-mode half-opening
  double arc_HF = DegToRad(130.0);  ///< upper-rim arc H..F
  double arc_BC = DegToRad(101.0);  ///< arc B..C
  double rim_width = 0.03;          ///< tyre width along y (simulation only)
  double l1_over_R = 0.8;           ///< OA / R (input of l1)
  double l4_over_R = 0.882966335;   ///< CD / R (input of l4)
  double l5_over_R = 0.9;           ///< AD / R (input of l5)
  double l6_over_R = 0.4;           ///< DE / R (input of l6)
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

/// Hip positions (+-x, +-y, z) from the body COM in {B}, leg order LF, RF, RH, LH, m.
std::array<Eigen::Vector3d, kNumLegs> MirroredHips(double x_m, double y_m, double z_m);

struct RobotDescription {
  LinkageGeometry linkage;
  LegMassModel leg_mass;
  BodyModel body;
  /// Hip O_i from the body COM, in {B}, m (the file gives LF; the others mirror it).
  std::array<Eigen::Vector3d, kNumLegs> p_BoH_B = MirroredHips(0.222, 0.193, 0.0);
  double theta_min = DegToRad(17.0), theta_max = DegToRad(160.0);  ///< linkage limits, rad
  double beta_min = DegToRad(-180.0), beta_max = DegToRad(180.0);  ///< leg rotation limits, rad
  MotorLimits motor;
  double gravity_mps2 = 9.81;

  double LegMass() const { return leg_mass.Total(); }
  double TotalMass() const { return body.mass_kg + kNumLegs * LegMass(); }
};

/// Every input field of a RobotDescription with its key in config/robot.yaml, range, unit and
/// meaning (see config_schema.hpp). hips.x/y/z visit p_BoH_B[kLF]; the linkage's derived
/// lengths are not visited (MakeLinkageGeometry builds them).
void VisitRobotDescription(ConfigVisitor& v, RobotDescription& d);

/// Throws ConfigError if a robot description is out of range or physically inconsistent: theta
/// and beta limits reversed, theta_min below theta0, a linkage that cannot close somewhere in
/// [theta_min, theta_max] (every construction step is sampled densely and must be finite, with
/// its acos/asin argument in range), or non-finite mass properties. The message names the keys
/// involved. `source` names the description in the message.
void ValidateRobotDescription(const RobotDescription& robot, const std::string& source);

/// Loads and validates a robot description. Throws ConfigError naming the key, value and
/// allowed range on any missing, malformed or inconsistent value (e.g. theta limits reversed).
RobotDescription LoadRobotDescription(const std::string& path);
/// Same, from YAML text (tests); `source` names it in errors.
RobotDescription LoadRobotDescriptionFromString(const std::string& yaml, const std::string& source);

/// Path of a shipped config file: in $LEGWHEEL_CONFIG_DIR if set, else in the installed
/// <prefix>/share/legwheel/config next to this executable, else in the source tree's config/.
std::string DefaultConfigPath(const std::string& file_name);

}  // namespace legwheel
