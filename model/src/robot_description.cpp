#include "legwheel/robot_description.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "legwheel/config_reader.hpp"
#include "legwheel/data_dirs.hpp"
#include "legwheel/linkage.hpp"
#include "legwheel/mass_properties.hpp"

namespace legwheel {
namespace {

[[noreturn]] void Inconsistent(const std::string& source, const std::string& what) {
  throw ConfigError(source + ": " + what);
}

std::string Deg(double rad) {
  std::ostringstream os;
  os.precision(6);
  os << RadToDeg(rad) << " deg";
  return os.str();
}

// The linkage's own derived values (MakeLinkageGeometry): lengths positive, acos in range.
void CheckLinkageConstants(const LinkageGeometry& g, const std::string& source) {
  const std::string arcs = "keys linkage.arc_HF_deg, linkage.arc_BC_deg, linkage.theta0_deg";
  if (!(g.arc_HF - g.arc_BC - g.theta0 > 0.0)) {
    Inconsistent(source, "the linkage cannot close: arc_HF - arc_BC - theta0 = " +
                             Deg(g.arc_HF - g.arc_BC - g.theta0) +
                             " must be > 0 (bar CF has no length; " + arcs + ")");
  }
  const double cos_bcf = (g.l3 * g.l3 + g.l7 * g.l7 - g.l_BF * g.l_BF) / (2.0 * g.l3 * g.l7);
  if (!(std::abs(cos_bcf) <= 1.0) || !std::isfinite(g.angle_BCF)) {
    std::ostringstream os;
    os << "the linkage cannot close: triangle B-C-F has acos argument " << cos_bcf
       << " outside [-1, 1] (" << arcs << ")";
    Inconsistent(source, os.str());
  }
}

bool Finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// The first construction step (leg_geometry.md, ConstructSideR) whose point is not finite at
// theta, with the keys that set it; "" when every point and its theta derivative is finite.
std::string FailedConstructionStep(const LinkageGeometry& g, double theta) {
  const LegPoints lp = ComputeLegPoints(g, theta, 0.0);
  const LegPointsRate rate = ComputeLegPointsRate(g, theta);
  const char* ratios = "keys linkage.l1_over_R, linkage.l5_over_R, linkage.l6_over_R";
  for (const SidePoints* s : {&lp.side[0], &lp.side[1], &rate.p.side[0], &rate.dp_dtheta.side[0],
                              &rate.p.side[1], &rate.dp_dtheta.side[1]}) {
    if (!Finite(s->E) || !Finite(s->D)) {
      return std::string(
                 "E: the crank tip A is out of reach of bar A-E, asin(|A_z| / l_AE) > 1 (") +
             ratios + ")";
    }
    if (!Finite(s->C)) {
      return std::string("C: triangle B-C-D cannot close, acos argument outside [-1, 1] (") +
             ratios + ", linkage.l4_over_R, linkage.arc_BC_deg)";
    }
    if (!Finite(s->F) || !Finite(s->G)) {
      return "G: the lower rim cannot reach the leg axis, asin(|F_z| / l8) > 1 (keys "
             "linkage.arc_HF_deg, linkage.arc_BC_deg, linkage.theta0_deg, linkage.l4_over_R)";
    }
    for (const Vec2* p : {&s->A, &s->B, &s->H, &s->U, &s->L}) {
      if (!Finite(*p)) return "a joint point is not finite (keys linkage.*)";
    }
  }
  return "";
}

// The linkage closes at every theta of [theta_min, theta_max] (0.25 deg grid and both ends),
// and the leg's mass properties are finite there (2 deg grid).
void CheckClosureOverRange(const RobotDescription& d, const std::string& source) {
  const double step = DegToRad(0.25);
  const int n = 1 + static_cast<int>(std::ceil((d.theta_max - d.theta_min) / step));
  for (int k = 0; k <= n; ++k) {
    const double theta = k == n ? d.theta_max : std::min(d.theta_max, d.theta_min + k * step);
    const std::string failed = FailedConstructionStep(d.linkage, theta);
    if (!failed.empty()) {
      Inconsistent(source, "the linkage cannot close at theta = " + Deg(theta) + " (in [" +
                               Deg(d.theta_min) + ", " + Deg(d.theta_max) +
                               "] of joint_limits.theta_min_deg/theta_max_deg): step " + failed);
    }
    if (k % 8 != 0 && k != n) continue;
    const LegMassProperties mp = ComputeLegMassProperties(d, theta);
    if (!std::isfinite(mp.mass_kg) || !std::isfinite(mp.R_m) || !std::isfinite(mp.I_c) ||
        !Finite(mp.com_H)) {
      Inconsistent(source, "the leg's mass properties are not finite at theta = " + Deg(theta) +
                               " (keys leg_mass.*, linkage.*)");
    }
  }
}

RobotDescription Load(const ConfigReader& cfg) {
  RobotDescription d = LoadWithVisitor<RobotDescription>(cfg, VisitRobotDescription);
  const LinkageGeometry& in = d.linkage;
  d.linkage = MakeLinkageGeometry(in.R, in.r, in.theta0, in.arc_HF, in.arc_BC, in.l1_over_R,
                                  in.l4_over_R, in.l5_over_R, in.l6_over_R, in.rim_width);
  const Eigen::Vector3d hip = d.p_BoH_B[kLF];
  d.p_BoH_B = MirroredHips(hip.x(), hip.y(), hip.z());
  ValidateRobotDescription(d, cfg.source());
  return d;
}

}  // namespace

void VisitRobotDescription(ConfigVisitor& v, RobotDescription& d) {
  LinkageGeometry& g = d.linkage;
  v.Number({"linkage.R", "m", "rim pitch radius", kRequired}, g.R, 0.01, 1.0);
  v.Number({"linkage.r", "m", "tyre thickness (contact surface at R + r)", kRequired}, g.r, 0.0,
           0.1);
  v.Number(
      {"linkage.rim_width", "m", "tyre width along y (simulation contact geometry)", kRequired},
      g.rim_width, 0.001, 0.2);
  v.Angle({"linkage.theta0_deg", "deg", "wheel-mode half-opening theta0", kRequired}, g.theta0, 1.0,
          45.0);
  v.Angle({"linkage.arc_HF_deg", "deg", "upper rim arc H..F", kRequired}, g.arc_HF, 90.0, 170.0);
  v.Angle({"linkage.arc_BC_deg", "deg", "arc B..C", kRequired}, g.arc_BC, 30.0, 150.0);
  v.Number({"linkage.l1_over_R", "", "OA / R", kRequired}, g.l1_over_R, 0.1, 1.0);
  v.Number({"linkage.l4_over_R", "", "CD / R", kRequired}, g.l4_over_R, 0.1, 2.0);
  v.Number({"linkage.l5_over_R", "", "AD / R", kRequired}, g.l5_over_R, 0.1, 2.0);
  v.Number({"linkage.l6_over_R", "", "DE / R", kRequired}, g.l6_over_R, 0.05, 2.0);
  // Masses must be positive: a zero-mass bar makes the simulated multibody singular.
  LegMassModel& m = d.leg_mass;
  v.Number({"leg_mass.crank", "kg", "crank O-A-B, one side", kRequired}, m.crank, 1e-4, 10.0);
  v.Number({"leg_mass.ade_bar", "kg", "bar A-D-E, one side", kRequired}, m.ade_bar, 1e-4, 10.0);
  v.Number({"leg_mass.dc_bar", "kg", "bar D-C, one side", kRequired}, m.dc_bar, 1e-4, 10.0);
  v.Number({"leg_mass.upper_rim", "kg", "upper rim H..F, one side", kRequired}, m.upper_rim, 1e-4,
           10.0);
  v.Number({"leg_mass.lower_rim", "kg", "lower rim F..G, one side", kRequired}, m.lower_rim, 1e-4,
           10.0);
  v.Number({"body.mass", "kg", "body mass without the legs", kRequired}, d.body.mass_kg, 0.1,
           1000.0);
  v.Numbers({"body.size", "m", "body box x, y, z (inertia of a solid box)", kRequired},
            d.body.size_m.data(), 3, 0.01, 5.0);
  Eigen::Vector3d& hip = d.p_BoH_B[kLF];
  v.Number({"hips.x", "m", "hip O_i at (+-x, +-y, z) from the body COM", kRequired}, hip.x(), 0.0,
           5.0);
  v.Number({"hips.y", "m", "see hips.x", kRequired}, hip.y(), 0.0, 5.0);
  v.Number({"hips.z", "m", "see hips.x", kRequired}, hip.z(), -1.0, 1.0);
  v.Angle({"joint_limits.theta_min_deg", "deg", "linkage limit, >= linkage.theta0_deg", kRequired},
          d.theta_min, 1.0, 170.0);
  v.Angle({"joint_limits.theta_max_deg", "deg", "linkage limit, > theta_min_deg", kRequired},
          d.theta_max, 1.0, 170.0);
  v.Angle({"joint_limits.beta_min_deg", "deg", "leg rotation limit", kRequired}, d.beta_min, -360.0,
          360.0);
  v.Angle({"joint_limits.beta_max_deg", "deg", "leg rotation limit, > beta_min_deg", kRequired},
          d.beta_max, -360.0, 360.0);
  v.Number({"motor.torque_limit_nm", "N m", "per motor", kRequired}, d.motor.torque_limit_nm, 0.1,
           1000.0);
  v.Number({"motor.speed_limit_radps", "rad/s", "per motor, for command validation", kRequired},
           d.motor.speed_limit_radps, 0.1, 1000.0);
  v.Number({"gravity", "m/s^2", "gravitational acceleration", kRequired}, d.gravity_mps2, 0.0,
           100.0);
}

void ValidateRobotDescription(const RobotDescription& d, const std::string& source) {
  CheckRanges(d, VisitRobotDescription, source);
  if (d.theta_min < d.linkage.theta0) {
    Inconsistent(source, "key 'joint_limits.theta_min_deg': " + Deg(d.theta_min) +
                             " is below linkage.theta0_deg (" + Deg(d.linkage.theta0) + ")");
  }
  if (d.theta_max <= d.theta_min) {
    Inconsistent(source,
                 "key 'joint_limits.theta_max_deg': must be greater than "
                 "joint_limits.theta_min_deg (limits reversed or equal)");
  }
  if (d.beta_max <= d.beta_min) {
    Inconsistent(source,
                 "key 'joint_limits.beta_max_deg': must be greater than "
                 "joint_limits.beta_min_deg (limits reversed or equal)");
  }
  CheckLinkageConstants(d.linkage, source);
  CheckClosureOverRange(d, source);
}

std::array<Eigen::Vector3d, kNumLegs> MirroredHips(double x_m, double y_m, double z_m) {
  std::array<Eigen::Vector3d, kNumLegs> p;
  p[kLF] = {x_m, y_m, z_m};
  p[kRF] = {x_m, -y_m, z_m};
  p[kRH] = {-x_m, -y_m, z_m};
  p[kLH] = {-x_m, y_m, z_m};
  return p;
}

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
  g.l1_over_R = l1_over_R;
  g.l4_over_R = l4_over_R;
  g.l5_over_R = l5_over_R;
  g.l6_over_R = l6_over_R;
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
