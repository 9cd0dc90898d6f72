#include "legwheel/robot_description.hpp"

#include <cmath>
#include <cstdlib>

#include "legwheel/config_reader.hpp"
#include "legwheel/data_dirs.hpp"

namespace legwheel {
namespace {

constexpr double kDeg = M_PI / 180.0;

RobotDescription Load(const ConfigReader& cfg) {
  cfg.RejectUnknownKeys({"linkage.R",
                         "linkage.r",
                         "linkage.rim_width",
                         "linkage.theta0_deg",
                         "linkage.arc_HF_deg",
                         "linkage.arc_BC_deg",
                         "linkage.l1_over_R",
                         "linkage.l4_over_R",
                         "linkage.l5_over_R",
                         "linkage.l6_over_R",
                         "leg_mass.crank",
                         "leg_mass.ade_bar",
                         "leg_mass.dc_bar",
                         "leg_mass.upper_rim",
                         "leg_mass.lower_rim",
                         "body.mass",
                         "body.size",
                         "hips.x",
                         "hips.y",
                         "hips.z",
                         "joint_limits.theta_min_deg",
                         "joint_limits.theta_max_deg",
                         "joint_limits.beta_min_deg",
                         "joint_limits.beta_max_deg",
                         "motor.torque_limit_nm",
                         "motor.speed_limit_radps",
                         "gravity"});
  RobotDescription d;
  d.linkage = MakeLinkageGeometry(
      cfg.Number("linkage.R", 0.01, 1.0), cfg.Number("linkage.r", 0.0, 0.1),
      cfg.Number("linkage.theta0_deg", 1.0, 45.0) * kDeg,
      cfg.Number("linkage.arc_HF_deg", 90.0, 170.0) * kDeg,
      cfg.Number("linkage.arc_BC_deg", 30.0, 150.0) * kDeg,
      cfg.Number("linkage.l1_over_R", 0.1, 1.0), cfg.Number("linkage.l4_over_R", 0.1, 2.0),
      cfg.Number("linkage.l5_over_R", 0.1, 2.0), cfg.Number("linkage.l6_over_R", 0.05, 2.0),
      cfg.Number("linkage.rim_width", 0.001, 0.2));
  // Masses must be positive: a zero-mass bar makes the simulated multibody singular.
  d.leg_mass.crank = cfg.Number("leg_mass.crank", 1e-4, 10.0);
  d.leg_mass.ade_bar = cfg.Number("leg_mass.ade_bar", 1e-4, 10.0);
  d.leg_mass.dc_bar = cfg.Number("leg_mass.dc_bar", 1e-4, 10.0);
  d.leg_mass.upper_rim = cfg.Number("leg_mass.upper_rim", 1e-4, 10.0);
  d.leg_mass.lower_rim = cfg.Number("leg_mass.lower_rim", 1e-4, 10.0);
  d.body.mass_kg = cfg.Number("body.mass", 0.1, 1000.0);
  const auto size = cfg.Numbers("body.size", 3, 0.01, 5.0);
  d.body.size_m = {size[0], size[1], size[2]};
  const double hx = cfg.Number("hips.x", 0.0, 5.0), hy = cfg.Number("hips.y", 0.0, 5.0),
               hz = cfg.Number("hips.z", -1.0, 1.0);
  d.p_BoH_B[kLF] = {hx, hy, hz};
  d.p_BoH_B[kRF] = {hx, -hy, hz};
  d.p_BoH_B[kRH] = {-hx, -hy, hz};
  d.p_BoH_B[kLH] = {-hx, hy, hz};
  const double theta0_deg = d.linkage.theta0 / kDeg;
  d.theta_min = cfg.Number("joint_limits.theta_min_deg", theta0_deg, 170.0) * kDeg;
  d.theta_max = cfg.Number("joint_limits.theta_max_deg", theta0_deg, 170.0) * kDeg;
  if (d.theta_max <= d.theta_min) {
    throw ConfigError(cfg.source() +
                      ": key 'joint_limits.theta_max_deg': must be greater than "
                      "joint_limits.theta_min_deg (limits reversed or equal)");
  }
  d.beta_min = cfg.Number("joint_limits.beta_min_deg", -360.0, 360.0) * kDeg;
  d.beta_max = cfg.Number("joint_limits.beta_max_deg", -360.0, 360.0) * kDeg;
  if (d.beta_max <= d.beta_min) {
    throw ConfigError(cfg.source() +
                      ": key 'joint_limits.beta_max_deg': must be greater than "
                      "joint_limits.beta_min_deg (limits reversed or equal)");
  }
  d.motor.torque_limit_nm = cfg.Number("motor.torque_limit_nm", 0.1, 1000.0);
  d.motor.speed_limit_radps = cfg.Number("motor.speed_limit_radps", 0.1, 1000.0);
  d.gravity_mps2 = cfg.Number("gravity", 0.0, 100.0);
  return d;
}

}  // namespace

LinkageGeometry MakeLinkageGeometry(double R, double r, double theta0, double arc_HF, double arc_BC,
                                    double l1_over_R, double l4_over_R, double l5_over_R,
                                    double l6_over_R, double rim_width) {
  LinkageGeometry g;
  g.R = R;
  g.r = r;
  g.theta0 = theta0;
  g.arc_HF = arc_HF;
  g.arc_BC = arc_BC;
  g.rim_width = rim_width;
  g.l1 = l1_over_R * R;
  g.l3 = 2.0 * R * std::sin(arc_BC / 2.0);
  g.l4 = l4_over_R * R;
  g.l5 = l5_over_R * R;
  g.l6 = l6_over_R * R;
  g.l7 = 2.0 * R * std::sin((arc_HF - arc_BC - theta0) / 2.0);
  g.l8 = 2.0 * R * std::sin((M_PI - arc_HF) / 2.0);
  g.l_AE = g.l5 + g.l6;
  g.l_BF = 2.0 * R * std::sin((arc_HF - theta0) / 2.0);
  g.angle_UBC = (M_PI - arc_BC) / 2.0;
  g.angle_LFG = arc_HF / 2.0;
  g.angle_BCF = std::acos((g.l3 * g.l3 + g.l7 * g.l7 - g.l_BF * g.l_BF) / (2.0 * g.l3 * g.l7));
  return g;
}

Eigen::Vector3d BodyModel::BoxInertia() const {
  const double x2 = size_m.x() * size_m.x(), y2 = size_m.y() * size_m.y(),
               z2 = size_m.z() * size_m.z();
  return mass_kg / 12.0 * Eigen::Vector3d(y2 + z2, x2 + z2, x2 + y2);
}

RobotDescription LoadRobotDescription(const std::string& path) {
  return Load(ConfigReader::FromFile(path));
}

RobotDescription LoadRobotDescriptionFromString(const std::string& yaml,
                                                const std::string& source) {
  return Load(ConfigReader::FromString(yaml, source));
}

std::string DefaultConfigPath(const std::string& file_name) {
  return DataDir("LEGWHEEL_CONFIG_DIR", "config", LEGWHEEL_DEFAULT_CONFIG_DIR) + "/" + file_name;
}

}  // namespace legwheel
