// model_info: prints the leg's joint points, rim frames and mass properties at a given theta,
// and the fitted R_m(theta), I_c(theta) polynomials with their maximum fit error.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "legwheel/cli_checks.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/logging.hpp"
#include "legwheel/mass_properties.hpp"
#include "legwheel/rim.hpp"
#include "legwheel/units.hpp"

namespace {

// {"theta_rad":..,"beta_rad":..,"points":{"R":{"A":[x,z],..},"L":{..}},
//  "segments":{"upper_L":[[x,z],..],..}} with 16 surface points per segment.
void PrintJson(const legwheel::RobotDescription& robot, const legwheel::LegPoints& lp, double theta,
               double beta) {
  using namespace legwheel;
  std::printf("{\"theta_rad\": %.9f, \"beta_rad\": %.9f, \"points\": {", theta, beta);
  const char* names[] = {"A", "B", "C", "D", "E", "F", "G", "H", "U", "L"};
  for (int s = 0; s < 2; ++s) {
    const SidePoints& p = lp.side[s];
    const Vec2* pts[] = {&p.A, &p.B, &p.C, &p.D, &p.E, &p.F, &p.G, &p.H, &p.U, &p.L};
    std::printf("%s\"%s\": {", s ? ", " : "", s == 0 ? "R" : "L");
    for (int k = 0; k < 10; ++k) {
      std::printf("%s\"%s\": [%.6f, %.6f]", k ? ", " : "", names[k], pts[k]->x(), pts[k]->y());
    }
    std::printf("}");
  }
  std::printf("}, \"segments\": {");
  const RimGeometry rim = ComputeRimGeometry(robot.linkage, theta);
  for (int s = 0; s < kNumSegments; ++s) {
    const SegmentFrame& f = rim.seg[s];
    std::printf("%s\"%s\": [", s ? ", " : "", kSegmentNames[s]);
    for (int k = 0; k < 16; ++k) {
      const double alpha = f.alpha_min + (f.alpha_max - f.alpha_min) * k / 15.0;
      const Vec2 p = EvaluateRimPoint(rim, static_cast<RimSegment>(s), alpha, beta).p_H;
      std::printf("%s[%.6f, %.6f]", k ? ", " : "", p.x(), p.y());
    }
    std::printf("]");
  }
  std::printf("}}\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legwheel;
  CLI::App app{"Leg-wheel model: kinematics and mass-property fits at one theta"};
  double theta_deg = 100.0, beta_deg = 0.0;
  std::string robot_path = DefaultConfigPath("robot.yaml");
  // Finite here; the linkage's own theta range is checked once the robot is loaded.
  app.add_option("--theta", theta_deg, "linkage half-opening theta, deg")
      ->capture_default_str()
      ->check(cli::FiniteRange(-360.0, 360.0));
  app.add_option("--beta", beta_deg, "leg rotation beta, deg")
      ->capture_default_str()
      ->check(cli::FiniteRange(-3600.0, 3600.0));
  app.add_option("--robot", robot_path, "robot description YAML")->capture_default_str();
  bool json = false;
  app.add_flag("--json", json,
               "print the joint points and the tyre-surface outline of every segment as JSON "
               "(hip frame, m), for plots");
  CLI11_PARSE(app, argc, argv);
  auto log = GetLogger("model_info");
  try {
    const RobotDescription robot = LoadRobotDescription(robot_path);
    const double theta = DegToRad(theta_deg), beta = DegToRad(beta_deg);
    if (theta < robot.theta_min || theta > robot.theta_max) {
      log->error("--theta {} deg is outside the linkage range [{}, {}] deg", theta_deg,
                 RadToDeg(robot.theta_min), RadToDeg(robot.theta_max));
      return 2;
    }
    const LegPoints lp = ComputeLegPoints(robot.linkage, theta, beta);
    if (json) {
      PrintJson(robot, lp, theta, beta);
      return 0;
    }
    std::printf("Joint points at theta = %.3f deg, beta = %.3f deg (hip frame x, z; m)\n",
                theta_deg, beta_deg);
    const char* names[] = {"A", "B", "C", "D", "E", "F", "G", "H", "U", "L"};
    for (int s = 0; s < 2; ++s) {
      const SidePoints& p = lp.side[s];
      const Vec2* pts[] = {&p.A, &p.B, &p.C, &p.D, &p.E, &p.F, &p.G, &p.H, &p.U, &p.L};
      std::printf("  side %s:", s == 0 ? "R" : "L");
      for (int k = 0; k < 10; ++k)
        std::printf(" %s(%+.5f, %+.5f)", names[k], pts[k]->x(), pts[k]->y());
      std::printf("\n");
    }
    std::printf("  |OG| = %.5f m\n", lp.side[0].G.norm());
    const RimGeometry rim = ComputeRimGeometry(robot.linkage, theta);
    std::printf("Contact segments (alpha range, deg)\n");
    for (int s = 0; s < kNumSegments; ++s) {
      const SegmentFrame& f = rim.seg[s];
      std::printf("  %-8s alpha in [%+7.2f, %+7.2f]\n", kSegmentNames[s], RadToDeg(f.alpha_min),
                  RadToDeg(f.alpha_max));
    }
    const LegMassProperties mp = ComputeLegMassProperties(robot, theta);
    std::printf("Leg mass %.4f kg, R_m = %.5f m, I_c = %.6f kg m^2\n", mp.mass_kg, mp.R_m, mp.I_c);
    const MassFits fits = FitMassProperties(robot);
    std::printf("Fits over theta in [%.0f, %.0f] deg (theta in rad):\n", RadToDeg(robot.theta_min),
                RadToDeg(robot.theta_max));
    std::printf("  R_m(theta) = %+.6e %+.6e t %+.6e t^2 %+.6e t^3 %+.6e t^4   max error %.2e m\n",
                fits.R_m.c[0], fits.R_m.c[1], fits.R_m.c[2], fits.R_m.c[3], fits.R_m.c[4],
                fits.R_m_max_error);
    std::printf(
        "  I_c(theta) = %+.6e %+.6e t %+.6e t^2 %+.6e t^3 %+.6e t^4   max error %.2e kg m^2\n",
        fits.I_c.c[0], fits.I_c.c[1], fits.I_c.c[2], fits.I_c.c[3], fits.I_c.c[4],
        fits.I_c_max_error);
    std::printf("  at theta: fitted R_m = %.5f m, I_c = %.6f kg m^2\n", fits.R_m.Eval(theta),
                fits.I_c.Eval(theta));
  } catch (const ConfigError& e) {
    log->error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {  // anything else: still a message and an exit code
    log->error("{}: {}", robot_path, e.what());
    return 2;
  }
  return 0;
}
