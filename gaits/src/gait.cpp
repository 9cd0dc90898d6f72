#include "legwheel/gaits/gait.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "legwheel/config_reader.hpp"
#include "legwheel/data_dirs.hpp"

#ifndef LEGWHEEL_GAIT_DIR
#define LEGWHEEL_GAIT_DIR "gaits/data"
#endif

namespace legwheel::gaits {
namespace {

constexpr double kDeg = M_PI / 180.0;

RimSegment ParseSegment(const std::string& s) {
  if (s == "toe") return RimSegment::kToe;
  if (s == "lower_L") return RimSegment::kLowerL;
  return RimSegment::kLowerR;  // the reader only lets "lower_R" through otherwise
}

[[noreturn]] void Bad(const Gait& g, const std::string& field, const std::string& what) {
  throw ConfigError(g.source + ": gait '" + g.name + "': " + field + ": " + what);
}

void CheckRange(const Gait& g, const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << "value " << v << " is outside the allowed range [" << lo << ", " << hi << "]";
    Bad(g, field, os.str());
  }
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

namespace {

Gait GaitFromReader(const ConfigReader& cfg, const std::string& source,
                    const GaitOptions& options) {
  Gait g;
  g.source = source;
  g.name = cfg.String("name");
  const std::string kind = cfg.String("kind", {"legged", "wheel", "climb", "transform"});
  g.kind = kind == "legged"  ? GaitKind::kLegged
           : kind == "wheel" ? GaitKind::kWheel
           : kind == "climb" ? GaitKind::kClimb
                             : GaitKind::kTransform;

  std::vector<std::string> known = {"name",          "kind",         "motion.speed_mps",
                                    "start.delay_s", "start.ramp_s", "start.stop_time_s"};
  g.speed_mps = cfg.Number("motion.speed_mps", 0.0, 1.5);
  g.start_delay_s = cfg.Number("start.delay_s", 0.0, 5.0, 0.2);
  g.ramp_s = cfg.Number("start.ramp_s", 0.1, 5.0, 1.0);
  g.stop_time_s = cfg.Number("start.stop_time_s", 0.0, 1.0e5, 0.0);

  if (g.kind == GaitKind::kWheel || g.kind == GaitKind::kTransform) {
    g.wheel_theta_rad = cfg.Number("wheel.theta_deg", 17.0, 25.0) * kDeg;
    known.push_back("wheel.theta_deg");
  }
  if (g.kind == GaitKind::kTransform) {
    TransformParams& tp = g.transform;
    tp.legged_gait = cfg.String("transform.legged_gait", {"walk", "trot"});
    tp.speed_mps = cfg.Number("transform.speed_mps", 0.02, 0.3);
    tp.wheel_time_s = cfg.Number("transform.wheel_time_s", 0.0, 60.0);
    tp.legged_time_s = cfg.Number("transform.legged_time_s", 2.0, 120.0);
    tp.wheel_after_s = cfg.Number("transform.wheel_after_s", 0.0, 60.0);
    tp.contact_deg = cfg.Number("transform.contact_deg", 55.0, 120.0);
    tp.accel_mps2 = cfg.Number("transform.accel_mps2", 0.05, 2.0, tp.accel_mps2);
    known.insert(known.end(),
                 {"transform.legged_gait", "transform.speed_mps", "transform.wheel_time_s",
                  "transform.legged_time_s", "transform.wheel_after_s", "transform.contact_deg",
                  "transform.accel_mps2"});
  } else if (g.kind != GaitKind::kWheel) {
    g.period_s = cfg.Number("timing.period_s", 0.2, 10.0);
    g.duty_factor = cfg.Number("timing.duty_factor", 0.3, 0.95);
    const std::vector<double> ph = cfg.Numbers("timing.phase_offset", kNumLegs, 0.0, 0.999999);
    std::copy(ph.begin(), ph.end(), g.phase_offset.begin());
    g.stand_height_m = cfg.Number("motion.stand_height_m", 0.1, 0.36);
    g.swing_height_m = cfg.Number("motion.swing_height_m", 0.005, 0.25);
    g.body_sway_m = cfg.Number("motion.body_sway_m", 0.0, 0.1, 0.0);
    const std::string seg = cfg.String("stance.segment", {"toe", "lower_L", "lower_R"});
    g.stance_segment = ParseSegment(seg);
    g.stance_segment_hind =
        ParseSegment(cfg.String("stance.segment_hind", {"toe", "lower_L", "lower_R"}, seg));
    if ((g.stance_segment == RimSegment::kToe) != (g.stance_segment_hind == RimSegment::kToe)) {
      Bad(g, "stance.segment_hind",
          "front and hind legs must both stand on the toe or both on a lower rim");
    }
    if (g.stance_segment == RimSegment::kToe) {
      g.foot_x_m = cfg.Number("stance.foot_x_m", -0.1, 0.1, 0.0);
      ToeSwingProfile& sw = g.swing;
      sw.lift_fraction = cfg.Number("swing.lift_fraction", 0.05, 0.6, sw.lift_fraction);
      sw.land_fraction = cfg.Number("swing.land_fraction", 0.05, 0.7, sw.land_fraction);
      sw.approach_height_m = cfg.Number("swing.approach_height_m", 0.0, 0.03, 0.0);
      sw.approach_fraction = cfg.Number("swing.approach_fraction", 0.0, 0.5, 0.0);
      sw.lift_hold_fraction = cfg.Number("swing.lift_hold_fraction", 0.0, 0.3, 0.0);
      sw.land_hold_fraction = cfg.Number("swing.land_hold_fraction", 0.0, 0.3, 0.0);
      sw.match_ground_speed = cfg.Bool("swing.match_ground_speed", false);
      sw.touchdown_height_m = cfg.Number("swing.touchdown_height_m", 0.0, 0.02, 0.0);
      sw.touchdown_height_hind_m =
          cfg.Number("swing.touchdown_height_hind_m", 0.0, 0.02, sw.touchdown_height_m);
      sw.load_fraction = cfg.Number("swing.load_fraction", 0.02, 0.3, sw.load_fraction);
      if (sw.lift_fraction + sw.land_fraction > 1.0)
        Bad(g, "swing.lift_fraction + swing.land_fraction", "must not exceed 1");
      if (sw.approach_fraction >= sw.land_fraction - 0.02)
        Bad(g, "swing.approach_fraction", "must be at least 0.02 below swing.land_fraction");
      if ((sw.approach_fraction > 0.0) != (sw.approach_height_m > 0.0))
        Bad(g, "swing.approach_height_m / swing.approach_fraction", "set both or neither");
      if (sw.lift_hold_fraction + sw.land_hold_fraction > 0.5)
        Bad(g, "swing.lift_hold_fraction + swing.land_hold_fraction", "must not exceed 0.5");
    } else {
      g.stance_theta_rad = cfg.Number("stance.theta_deg", 30.0, 160.0) * kDeg;
    }
    known.insert(known.end(), {"timing.period_s",
                               "timing.duty_factor",
                               "timing.phase_offset",
                               "motion.stand_height_m",
                               "motion.swing_height_m",
                               "motion.body_sway_m",
                               "stance.segment",
                               "stance.segment_hind",
                               "stance.foot_x_m",
                               "stance.theta_deg",
                               "swing.lift_fraction",
                               "swing.land_fraction",
                               "swing.approach_height_m",
                               "swing.approach_fraction",
                               "swing.lift_hold_fraction",
                               "swing.land_hold_fraction",
                               "swing.match_ground_speed",
                               "swing.touchdown_height_m",
                               "swing.touchdown_height_hind_m",
                               "swing.load_fraction"});
  }
  if (g.kind == GaitKind::kClimb) {
    if (g.stance_segment != RimSegment::kToe)
      Bad(g, "stance.segment", "the climb needs toe stance");
    g.stairs.num_steps = static_cast<int>(cfg.Integer("stairs.num_steps", 1, 10));
    g.stairs.rise_m = cfg.Number("stairs.rise_m", 0.02, 0.2);
    g.stairs.depth_m = cfg.Number("stairs.depth_m", 0.2, 1.0);
    g.stairs.start_x_m = cfg.Number("stairs.start_x_m", 0.4, 5.0);
    g.stairs.top_depth_m = cfg.Number("stairs.top_depth_m", 0.6, 10.0, 1.5);
    g.climb.edge_margin_m = cfg.Number("climb.edge_margin_m", 0.0, 0.2, 0.05);
    g.climb.nosing_margin_m = cfg.Number("climb.nosing_margin_m", 0.0, 0.2, 0.04);
    g.climb.end_x_m = cfg.Number("climb.end_x_m", 0.0, 20.0, 0.0);
    g.climb.pitch_gain = cfg.Number("climb.pitch_gain", 0.0, 1.5, 1.0);
    g.climb.foothold_tilt = cfg.Number("climb.foothold_tilt", 0.0, 1.0, 0.0);
    g.climb.stance_press_m = cfg.Number("climb.stance_press_m", 0.0, 0.05, 0.0);
    g.climb.keep_com_inside = cfg.Bool("climb.keep_com_inside", false);
    g.climb.com_margin_m = cfg.Number("climb.com_margin_m", 0.0, 0.15, 0.04);
    g.climb.rim_on_edge = cfg.Bool("climb.rim_on_edge", false);
    g.climb.edge_before_m = cfg.Number("climb.edge_before_m", -0.2, 0.3, g.climb.edge_before_m);
    g.climb.edge_after_m = cfg.Number("climb.edge_after_m", -0.2, 0.3, g.climb.edge_after_m);
    g.climb.edge_radius_m = cfg.Number("climb.edge_radius_m", 0.0, 0.03, g.climb.edge_radius_m);
    known.insert(known.end(), {"stairs.num_steps", "stairs.rise_m", "stairs.depth_m",
                               "stairs.start_x_m", "stairs.top_depth_m", "climb.edge_margin_m",
                               "climb.nosing_margin_m", "climb.end_x_m", "climb.pitch_gain",
                               "climb.foothold_tilt", "climb.stance_press_m", "climb.com_margin_m",
                               "climb.keep_com_inside", "climb.rim_on_edge", "climb.edge_before_m",
                               "climb.edge_after_m", "climb.edge_radius_m"});
  }
  // Measured working ranges (optional).
  auto range = [&](const std::string& key, double lo, double hi, std::array<double, 2>* out) {
    known.push_back(key);
    if (!cfg.Has(key)) return;
    const std::vector<double> v = cfg.Numbers(key, 2, lo, hi);
    if (v[0] > v[1]) Bad(g, key, "needs [lo, hi] with lo <= hi");
    *out = {v[0], v[1]};
  };
  range("limits.stand_height_m", 0.1, 0.36, &g.limits.stand_height_m);
  range("limits.swing_height_m", 0.005, 0.25, &g.limits.swing_height_m);
  range("limits.stair_rise_m", 0.02, 0.2, &g.limits.stair_rise_m);
  range("limits.stair_run_m", 0.2, 1.0, &g.limits.stair_run_m);
  cfg.RejectUnknownKeys(known);
  ValidateGait(g);

  // User overrides (NaN keeps the file's value); validated with the option's name.
  auto apply = [&](double opt, double* field) {
    if (!std::isnan(opt)) *field = opt;
  };
  const double file_speed = g.speed_mps;
  apply(options.speed_mps, &g.speed_mps);
  if (g.kind == GaitKind::kClimb && g.speed_mps > 0.0) {
    // The climb's stride is set by the stair (footholds on the treads): a speed override
    // changes the cadence, not the stride.
    g.period_s *= file_speed / g.speed_mps;
  }
  apply(options.stand_height_m, &g.stand_height_m);
  apply(options.swing_height_m, &g.swing_height_m);
  apply(options.stair_height_m, &g.stairs.rise_m);
  apply(options.stair_depth_m, &g.stairs.depth_m);
  apply(options.stair_start_x_m, &g.stairs.start_x_m);
  // Options outside the measured working ranges are refused.
  auto within = [&](double opt, const std::array<double, 2>& r, const char* flag,
                    const char* what) {
    if (std::isnan(opt) || std::isnan(r[0]) || (opt >= r[0] - 1e-9 && opt <= r[1] + 1e-9)) return;
    std::ostringstream os;
    os << flag << " " << opt << ": outside the range [" << r[0] << ", " << r[1] << "] m in which "
       << what << " was measured to work (limits in " << source << ")";
    throw ConfigError(source + ": gait '" + g.name + "': " + os.str());
  };
  within(options.stand_height_m, g.limits.stand_height_m, "--stand-height", "this gait");
  within(options.swing_height_m, g.limits.swing_height_m, "--swing-height", "this gait");
  within(options.stair_height_m, g.limits.stair_rise_m, "--stair-height", "the climb");
  within(options.stair_depth_m, g.limits.stair_run_m, "--stair-depth", "the climb");
  g.source += " (with options)";
  ValidateGait(g);
  return g;
}

}  // namespace

Gait LoadGait(const std::string& path, const GaitOptions& options) {
  return GaitFromReader(ConfigReader::FromFile(path), path, options);
}

Gait LoadGaitFromString(const std::string& yaml, const std::string& source,
                        const GaitOptions& options) {
  return GaitFromReader(ConfigReader::FromString(yaml, source), source, options);
}

void ValidateGait(const Gait& g) {
  CheckRange(g, "speed_mps", g.speed_mps, 0.0, 1.5);
  CheckRange(g, "start.delay_s", g.start_delay_s, 0.0, 5.0);
  CheckRange(g, "start.ramp_s", g.ramp_s, 0.1, 5.0);
  if (g.stop_time_s > 0.0 && g.stop_time_s < g.start_delay_s + g.ramp_s) {
    Bad(g, "start.stop_time_s", "must be 0 (never) or after start.delay_s + start.ramp_s");
  }
  if (g.kind == GaitKind::kWheel || g.kind == GaitKind::kTransform) {
    CheckRange(g, "wheel.theta_deg", g.wheel_theta_rad / kDeg, 17.0, 25.0);
  }
  if (g.kind == GaitKind::kTransform) {
    // Speeds are the options' (--speed), so the range is stated for the option too.
    CheckRange(g, "speed_mps (--speed)", g.speed_mps, 0.15, 0.6);
    CheckRange(g, "transform.speed_mps", g.transform.speed_mps, 0.02, 0.3);
    if (g.transform.speed_mps > g.speed_mps) {
      Bad(g, "transform.speed_mps", "must not exceed the wheel speed (motion.speed_mps / --speed)");
    }
    return;
  }
  if (g.kind == GaitKind::kWheel) return;
  CheckRange(g, "timing.period_s", g.period_s, 0.2, 10.0);
  CheckRange(g, "timing.duty_factor", g.duty_factor, 0.3, 0.95);
  for (int i = 0; i < kNumLegs; ++i) {
    CheckRange(g, std::string("timing.phase_offset[") + kLegNames[i] + "]", g.phase_offset[i], 0.0,
               0.999999);
  }
  CheckRange(g, "stand_height_m", g.stand_height_m, 0.1, 0.36);
  CheckRange(g, "swing_height_m", g.swing_height_m, 0.005, 0.25);
  CheckRange(g, "motion.body_sway_m", g.body_sway_m, 0.0, 0.1);
  auto half_apart = [](double a, double b) { return std::abs(std::abs(a - b) - 0.5) < 1e-9; };
  if (g.body_sway_m > 0.0 && !(half_apart(g.phase_offset[kLF], g.phase_offset[kRF]) &&
                               half_apart(g.phase_offset[kRH], g.phase_offset[kLH]))) {
    Bad(g, "motion.body_sway_m",
        "sway needs LF/RF and RH/LH half a period apart (a four-beat walk)");
  }
  if (g.kind == GaitKind::kClimb) {
    CheckRange(g, "stair_height_m", g.stairs.rise_m, 0.02, 0.2);
    CheckRange(g, "stair_depth_m", g.stairs.depth_m, 0.2, 1.0);
    CheckRange(g, "stair_start_x_m", g.stairs.start_x_m, 0.4, 5.0);
    if (g.speed_mps <= 0.0) Bad(g, "speed_mps", "the climb needs a positive speed");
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
