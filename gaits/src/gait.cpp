#include "legwheel/gaits/gait.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "legwheel/config_reader.hpp"
#include "legwheel/data_dirs.hpp"

#ifndef LEGWHEEL_GAIT_DIR
#define LEGWHEEL_GAIT_DIR "gaits/data"
#endif

namespace legwheel::gaits {
namespace {

[[noreturn]] void Bad(const Gait& g, const std::string& field, const std::string& what) {
  throw ConfigError(g.source + ": gait '" + g.name + "': " + field + ": " + what);
}

// Smooth step 3u^2 - 2u^3 on [0, 1] and its integral u^3 - u^4 / 2.
double Smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}
double SmoothIntegral(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u - 0.5 * u * u * u * u;
}

}  // namespace

double StanceLoadOffset(const ToeSwingProfile& swing, int leg, double u) {
  const bool hind = leg == kRH || leg == kLH;
  const double h = hind && !std::isnan(swing.touchdown_height_hind_m)
                       ? swing.touchdown_height_hind_m
                       : swing.touchdown_height_m;
  if (h <= 0.0) return 0.0;
  return h * (1.0 - Smooth(u / swing.load_fraction));
}

const char* ToString(GaitKind kind) {
  switch (kind) {
    case GaitKind::kLegged:
      return "legged";
    case GaitKind::kWheel:
      return "wheel";
    case GaitKind::kClimb:
      return "climb";
    case GaitKind::kTransform:
      return "transform";
    case GaitKind::kWheelLift:
      return "wheel_lift";
  }
  return "unknown";
}

double StairGeometry::HeightAt(double x_W_m) const {
  if (x_W_m < start_x_m) return 0.0;
  const int k =
      std::min(num_steps, 1 + static_cast<int>(std::floor((x_W_m - start_x_m) / depth_m)));
  return k * rise_m;
}

std::string GaitFilePath(const std::string& scenario, const std::string& gait_dir) {
  const std::string dir =
      !gait_dir.empty() ? gait_dir : DataDir("LEGWHEEL_GAIT_DIR", "gaits", LEGWHEEL_GAIT_DIR);
  return dir + "/" + scenario + ".yaml";
}

void ValidateGait(const Gait& g) {
  // Every field in its file range (VisitGait), then the rules between fields.
  CheckRanges(g, VisitGait, g.source + ": gait '" + g.name + "'");
  if (g.stop_time_s > 0.0 && g.stop_time_s < g.start_delay_s + g.ramp_s) {
    Bad(g, "start.stop_time_s", "must be 0 (never) or after start.delay_s + start.ramp_s");
  }
  if (g.kind == GaitKind::kTransform) {
    if (g.transform.speed_mps > g.speed_mps) {
      Bad(g, "transform.speed_mps", "must not exceed the wheel speed (motion.speed_mps / --speed)");
    }
    return;
  }
  if (g.kind == GaitKind::kWheel || g.kind == GaitKind::kWheelLift) return;
  auto half_apart = [](double a, double b) { return std::abs(std::abs(a - b) - 0.5) < 1e-9; };
  if (g.body_sway_m > 0.0 && !(half_apart(g.phase_offset[kLF], g.phase_offset[kRF]) &&
                               half_apart(g.phase_offset[kRH], g.phase_offset[kLH]))) {
    Bad(g, "motion.body_sway_m",
        "sway needs LF/RF and RH/LH half a period apart (a four-beat walk)");
  }
  if (g.kind == GaitKind::kClimb && g.speed_mps <= 0.0) {
    Bad(g, "speed_mps", "the climb needs a positive speed");
  }
}

RimSegment StanceSegment(const Gait& gait, int leg) {
  return (leg == kLF || leg == kRF) ? gait.stance_segment : gait.stance_segment_hind;
}

double LegPhase(const Gait& gait, int leg, double t_s) {
  const double p = t_s / gait.period_s + gait.phase_offset[leg];
  return p - std::floor(p);
}

bool ScheduledStance(const Gait& gait, int leg, double t_s) {
  return LegPhase(gait, leg, t_s) < gait.duty_factor;
}

double GaitWeight(const Gait& gait, double t_s) {
  const double up = Smooth((t_s - gait.start_delay_s) / gait.ramp_s);
  if (gait.stop_time_s <= 0.0) return up;
  return up * (1.0 - Smooth((t_s - gait.stop_time_s) / gait.ramp_s));
}

double GaitWeightIntegral(const Gait& gait, double t_s) {
  const double T = gait.ramp_s;
  const double u = (t_s - gait.start_delay_s) / T;
  double d = T * SmoothIntegral(u) + std::max(0.0, t_s - gait.start_delay_s - T);
  if (gait.stop_time_s > 0.0) {
    // Subtract the integral of the ramp-down 1 - w over [stop, t].
    const double v = (t_s - gait.stop_time_s) / T;
    d -= T * SmoothIntegral(v) + std::max(0.0, t_s - gait.stop_time_s - T);
  }
  return d;
}

}  // namespace legwheel::gaits
