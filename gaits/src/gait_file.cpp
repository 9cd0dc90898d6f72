// Gait files (gaits/data/*.yaml): every key once, in VisitGait; the rules between fields in
// CheckGaitFileRules; then the user's options on top.
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/gait.hpp"

namespace legwheel::gaits {
namespace {

constexpr std::initializer_list<std::pair<const char*, RimSegment>> kStanceSegments = {
    {"toe", RimSegment::kToe}, {"lower_L", RimSegment::kLowerL}, {"lower_R", RimSegment::kLowerR}};

void VisitToeSwing(ConfigVisitor& v, Gait& g) {
  v.Number({"stance.foot_x_m", "m", "toe stance: x of the toe below the hip at mid-stance"},
           g.foot_x_m, -0.1, 0.1);
  ToeSwingProfile& sw = g.swing;
  v.Number({"swing.lift_fraction", "", "toe rises to the apex over this fraction of the swing"},
           sw.lift_fraction, 0.05, 0.6);
  v.Number({"swing.land_fraction", "", "toe descends from the apex over this last fraction"},
           sw.land_fraction, 0.05, 0.7);
  v.Number({"swing.approach_height_m", "m", "touch-down approach from this height; 0 = none"},
           sw.approach_height_m, 0.0, 0.03);
  v.Number({"swing.approach_fraction", "", "... over this last fraction of the swing"},
           sw.approach_fraction, 0.0, 0.5);
  v.Number({"swing.lift_hold_fraction", "", "toe keeps the stance's velocity at the start"},
           sw.lift_hold_fraction, 0.0, 0.3);
  v.Number({"swing.land_hold_fraction", "", "... and at the end of the swing"},
           sw.land_hold_fraction, 0.0, 0.3);
  v.Bool({"swing.match_ground_speed", "", "superpose the stance's ground speed on the swing"},
         sw.match_ground_speed);
  v.Number({"swing.touchdown_height_m", "m", "soft loading: swing ends this far above stance"},
           sw.touchdown_height_m, 0.0, 0.02);
  v.Number({"swing.touchdown_height_hind_m", "m",
            "the same for the hind legs (default: touchdown_height_m)"},
           sw.touchdown_height_hind_m, 0.0, 0.02);
  v.Number({"swing.load_fraction", "", "soft loading over this fraction of the stance"},
           sw.load_fraction, 0.02, 0.3);
}

void VisitFeedback(ConfigVisitor& v, Gait& g) {
  AttitudeFeedback& f = g.feedback;
  v.Number({"feedback.foothold_pitch_gain", "",
            "stance points follow the line of gravity: gain x stand height x tan(pitch); 0 = off"},
           f.foothold_pitch_gain, 0.0, 2.0);
  v.Angle({"feedback.pitch_deadband_deg", "deg", "... of the pitch beyond this dead band"},
          f.pitch_deadband_rad, 0.0, 10.0);
  v.Number({"feedback.filter_s", "s", "time constant of the attitude low-pass"}, f.filter_s, 0.05,
           10.0);
  v.Number({"feedback.max_shift_m", "m", "bound of the fore-aft shift"}, f.max_shift_m, 0.0, 0.08);
  v.Number({"feedback.min_rim_clearance_m", "m",
            "lower-rim legs: the shift is reduced so that the upper rim stays this far above the "
            "lower rim's lowest point (or the plan's clearance); 0 = off"},
           f.min_rim_clearance_m, 0.0, 0.05);
  v.Number({"feedback.heading_gain", "1/rad",
            "heading hold: the left / right legs' stride scaled by 1 -+ gain x the yaw turned "
            "since the start (beyond the dead band); 0 = off"},
           f.heading_gain, 0.0, 5.0);
  v.Angle({"feedback.heading_deadband_deg", "deg", "... of the yaw beyond this dead band"},
          f.heading_deadband_rad, 0.0, 30.0);
  v.Number({"feedback.heading_filter_s", "s", "... low-passed over this"}, f.heading_filter_s, 0.01,
           10.0);
  v.Number({"feedback.heading_max_scale", "", "... the stride scaled by at most this fraction"},
           f.heading_max_scale, 0.0, 0.5);
  LoadFeedback& l = g.load_feedback;
  v.Number({"feedback.load_extend_rate_mps", "m/s",
            "load feedback: an under-loaded stance leg extends at up to this rate; 0 = off"},
           l.extend_rate_mps, 0.0, 1.0);
  v.Number({"feedback.load_low_share", "",
            "... while its vertical force is below this fraction of the stance legs' mean"},
           l.low_share, 0.0, 1.0);
  v.Number({"feedback.load_target_share", "",
            "... and then until it carries this fraction (at least load_low_share)"},
           l.target_share, 0.0, 1.5);
  v.Number({"feedback.load_high_share", "",
            "a stance leg above this multiple of the mean shortens; 0 = never"},
           l.high_share, 0.0, 4.0);
  v.Number({"feedback.load_max_extend_m", "m", "bound of the extension"}, l.max_extend_m, 0.0,
           0.04);
  v.Number({"feedback.load_max_shorten_m", "m", "bound of the shortening"}, l.max_shorten_m, 0.0,
           0.03);
  v.Number({"feedback.load_stance_from", "", "regulated from this stance fraction"}, l.stance_from,
           0.0, 1.0);
  v.Number({"feedback.load_stance_to", "", "... to this stance fraction"}, l.stance_to, 0.0, 1.0);
  v.Number({"feedback.load_stance_from_hind", "",
            "the hind legs regulated from this stance fraction (default: load_stance_from)"},
           l.stance_from_hind, 0.0, 1.0);
  v.Number(
      {"feedback.load_stance_to_hind", "", "... to this stance fraction (default: load_stance_to)"},
      l.stance_to_hind, 0.0, 1.0);
  v.Number({"feedback.load_early_contact_n", "N",
            "late swing: a leg above this vertical force stops descending; 0 = off"},
           l.early_contact_n, 0.0, 200.0);
  v.Number({"feedback.load_early_from", "", "... from this swing fraction on"}, l.early_from, 0.0,
           1.0);
  v.Number({"feedback.load_swing_contact_n", "N",
            "mid-swing: a leg above this vertical force lifts for the rest of the swing; 0 = off"},
           l.swing_contact_n, 0.0, 300.0);
  v.Number(
      {"feedback.load_swing_lift_rate_mps", "m/s", "... at this rate (at most load_max_shorten_m)"},
      l.swing_lift_rate_mps, 0.0, 0.5);
  v.Number({"feedback.load_swing_from", "", "... from this swing fraction"}, l.swing_from, 0.0,
           1.0);
  v.Number({"feedback.load_swing_to", "", "... to this swing fraction"}, l.swing_to, 0.0, 1.0);
  v.Number({"feedback.load_strike_contact_n", "N",
            "swing strike: a leg whose ground force (magnitude, from its torques) exceeds this "
            "stops where it is in the world (its fore-aft motion and descent) for the rest of "
            "the swing; 0 = off"},
           l.strike_contact_n, 0.0, 500.0);
  v.Number({"feedback.load_strike_from", "", "... from this swing fraction on"}, l.strike_from, 0.0,
           1.0);
  v.Number({"feedback.load_strike_max_shift_m", "m", "... at most this far behind the plan"},
           l.strike_max_shift_m, 0.0, 0.1);
  v.Number({"feedback.load_fade_fraction", "", "the offset returns to 0 over this swing fraction"},
           l.fade_fraction, 0.05, 1.0);
  v.Number({"feedback.load_filter_s", "s", "time constant of the force low-pass"}, l.filter_s, 0.0,
           0.2);
  v.Number({"feedback.load_level_roll_gain", "",
            "levelling: offsets level the body's roll deviation from its slow mean; 0 = off"},
           l.level_roll_gain, 0.0, 2.0);
  v.Number({"feedback.load_level_pitch_gain", "", "... and its pitch deviation; 0 = off"},
           l.level_pitch_gain, 0.0, 2.0);
  v.Angle({"feedback.load_level_deadband_deg", "deg", "... beyond this dead band"},
          l.level_deadband_rad, 0.0, 20.0);
  v.Number({"feedback.load_level_filter_s", "s", "... of the attitude low-passed over this"},
           l.level_filter_s, 0.0, 1.0);
  v.Number({"feedback.load_level_mean_s", "s", "... from its mean over this (the ground's slope)"},
           l.level_mean_s, 0.1, 20.0);
}

void VisitClimb(ConfigVisitor& v, Gait& g) {
  StairGeometry& s = g.stairs;
  v.Int({"stairs.num_steps", "", "number of steps", kRequired}, s.num_steps, 1, 10);
  v.Number({"stairs.rise_m", "m", "height of every step", kRequired}, s.rise_m, kStairRiseRangeM[0],
           kStairRiseRangeM[1]);
  v.Number({"stairs.depth_m", "m", "tread depth of every step but the top one", kRequired},
           s.depth_m, kStairRunRangeM[0], kStairRunRangeM[1]);
  v.Number({"stairs.start_x_m", "m", "x of the first riser in {W}", kRequired}, s.start_x_m, 0.4,
           5.0);
  v.Number({"stairs.top_depth_m", "m", "tread depth of the top step"}, s.top_depth_m, 0.6, 10.0);
  ClimbParams& c = g.climb;
  v.Number({"climb.edge_margin_m", "m", "toe centre at least this far in front of a riser"},
           c.edge_margin_m, 0.0, 0.2);
  v.Number({"climb.nosing_margin_m", "m", "and this far behind a tread's front edge"},
           c.nosing_margin_m, 0.0, 0.2);
  v.Number({"climb.end_x_m", "m", "stop here; 0 = rear hips past the last nosing"}, c.end_x_m, 0.0,
           20.0);
  v.Number({"climb.pitch_gain", "", "fraction of the stair slope the body pitches"}, c.pitch_gain,
           0.0, 1.5);
  v.Number({"climb.foothold_tilt", "", "0: footholds below the hips in {W}; 1: along body -z"},
           c.foothold_tilt, 0.0, 1.0);
  v.Number({"climb.stance_press_m", "m", "toe targets this far below the tread in stance"},
           c.stance_press_m, 0.0, 0.05);
  v.Bool({"climb.keep_com_inside", "", "shift the body fore-aft to keep the COM over the support"},
         c.keep_com_inside);
  v.Number({"climb.com_margin_m", "m", "... by this margin"}, c.com_margin_m, 0.0, 0.15);
  v.Bool({"climb.rim_on_edge", "", "lay an upper rim on the nosing of each riser (paper's climb)"},
         c.rim_on_edge);
  v.Number({"climb.edge_before_m", "m", "rim on edge: touch-down hip x window behind the riser"},
           c.edge_before_m, -0.2, 0.3);
  v.Number({"climb.edge_after_m", "m", "... and in front of it"}, c.edge_after_m, -0.2, 0.3);
  v.Number({"climb.edge_radius_m", "m", "rounding radius of the simulated nosings"},
           c.edge_radius_m, 0.0, 0.03);
  v.Number({"climb.stride_m", "m", "rim on edge: how far a swing moves a foothold ahead"},
           c.stride_m, 0.04, 0.3);
  v.Number({"climb.swing_time_s", "s", "rim on edge: duration of one leg's swing"}, c.swing_time_s,
           0.2, 5.0);
  v.Angle(
      {"climb.edge_normal_deg", "deg", "rim on edge: largest nosing normal angle from vertical"},
      c.edge_normal_rad, 0.0, 60.0);
  v.Bool({"climb.closed_loop", "", "re-anchor footholds on leg odometry, wait for touch-downs"},
         c.closed_loop);
}

void VisitTransform(ConfigVisitor& v, Gait& g) {
  TransformParams& t = g.transform;
  v.Choice({"transform.legged_gait", "", "gait file run between the transformations", kRequired},
           t.legged_gait, {"walk", "trot"});
  v.Number({"transform.speed_mps", "m/s", "body speed at the start of opening / end of closing",
            kRequired},
           t.speed_mps, 0.02, 0.3);
  v.Number({"transform.wheel_time_s", "s", "rolling at full speed before the first transformation",
            kRequired},
           t.wheel_time_s, 0.0, 60.0);
  v.Number({"transform.legged_time_s", "s", "legged gait time (its start to its stop)", kRequired},
           t.legged_time_s, 2.0, 120.0);
  v.Number({"transform.wheel_after_s", "s", "rolling after the second transformation", kRequired},
           t.wheel_after_s, 0.0, 60.0);
  v.Number(
      {"transform.contact_deg", "deg", "wheel contact |alpha| where opening starts", kRequired},
      t.contact_deg, 55.0, 120.0);
  v.Number({"transform.accel_mps2", "m/s^2", "wheel speed changes at this rate"}, t.accel_mps2,
           0.05, 2.0);
}

void VisitLift(ConfigVisitor& v, Gait& g) {
  LiftParams& l = g.lift;
  std::string leg = kLegNames[l.leg];
  v.Choice({"lift.leg", "", "the leg lifted", kRequired}, leg, {"LF", "RF", "RH", "LH"});
  for (int i = 0; i < kNumLegs; ++i)
    if (leg == kLegNames[i]) l.leg = i;
  v.Number({"lift.height_m", "m", "body rise = clearance of the lifted wheel", kRequired},
           l.height_m, 0.01, 0.06);
  v.Number({"lift.shift_m", "m", "contact shift of the two legs beside the lifted one"}, l.shift_m,
           0.0, 0.08);
  v.Number({"lift.roll_time_s", "s", "rolling at full speed before the stop (at least)"},
           l.roll_time_s, 0.0, 60.0);
  v.Number({"lift.open_s", "s", "opening (and closing) of the other legs"}, l.open_s, 0.5, 5.0);
  v.Number({"lift.hold_s", "s", "time held lifted"}, l.hold_s, 0.2, 30.0);
  v.Number({"lift.roll_after_s", "s", "rolling at full speed after putting it down"},
           l.roll_after_s, 0.0, 60.0);
  v.Number({"lift.accel_mps2", "m/s^2", "wheel speed changes at this rate"}, l.accel_mps2, 0.05,
           2.0);
  v.Number({"lift.beta_return_fraction", "",
            "share of the closing after which the legs beside the lifted one are back at the "
            "rolling phase in beta (the rest of it lowers the body only)"},
           l.beta_return_fraction, 0.5, 1.0);
}

// Ranges a gait was measured to work in; not stated = the whole range of the key.
void VisitLimits(ConfigVisitor& v, Gait& g) {
  GaitLimits& l = g.limits;
  v.Numbers({"limits.stand_height_m", "m", "[lo, hi] --stand-height measured to work"},
            l.stand_height_m.data(), 2, kStandHeightRangeM[0], kStandHeightRangeM[1]);
  v.Numbers({"limits.swing_height_m", "m", "[lo, hi] --swing-height measured to work"},
            l.swing_height_m.data(), 2, kSwingHeightRangeM[0], kSwingHeightRangeM[1]);
  if (g.kind != GaitKind::kClimb) return;
  v.Numbers({"limits.stair_rise_m", "m", "[lo, hi] --stair-height the climb plans"},
            l.stair_rise_m.data(), 2, kStairRiseRangeM[0], kStairRiseRangeM[1]);
  v.Numbers({"limits.stair_run_m", "m", "[lo, hi] --stair-depth the climb plans"},
            l.stair_run_m.data(), 2, kStairRunRangeM[0], kStairRunRangeM[1]);
}

[[noreturn]] void Bad(const Gait& g, const std::string& field, const std::string& what) {
  throw ConfigError(g.source + ": gait '" + g.name + "': " + field + ": " + what);
}

// The rules between fields of a gait file (single-field ranges are in VisitGait).
void CheckGaitFileRules(const Gait& g) {
  if (g.kind == GaitKind::kWheel || g.kind == GaitKind::kWheelLift) return;
  if ((g.stance_segment == RimSegment::kToe) != (g.stance_segment_hind == RimSegment::kToe)) {
    Bad(g, "stance.segment_hind",
        "front and hind legs must both stand on the toe or both on a lower rim");
  }
  const ToeSwingProfile& sw = g.swing;
  if (g.stance_segment == RimSegment::kToe) {
    if (sw.lift_fraction + sw.land_fraction > 1.0)
      Bad(g, "swing.lift_fraction + swing.land_fraction", "must not exceed 1");
    if (sw.approach_fraction >= sw.land_fraction - 0.02)
      Bad(g, "swing.approach_fraction", "must be at least 0.02 below swing.land_fraction");
    if ((sw.approach_fraction > 0.0) != (sw.approach_height_m > 0.0))
      Bad(g, "swing.approach_height_m / swing.approach_fraction", "set both or neither");
    if (sw.lift_hold_fraction + sw.land_hold_fraction > 0.5)
      Bad(g, "swing.lift_hold_fraction + swing.land_hold_fraction", "must not exceed 0.5");
  }
  const LoadFeedback& lf = g.load_feedback;
  if (lf.stance_from >= lf.stance_to)
    Bad(g, "feedback.load_stance_from", "must be below feedback.load_stance_to");
  if (lf.stance_from_hind >= lf.stance_to_hind)
    Bad(g, "feedback.load_stance_from_hind", "must be below feedback.load_stance_to_hind");
  if (lf.swing_from >= lf.swing_to)
    Bad(g, "feedback.load_swing_from", "must be below feedback.load_swing_to");
  if (lf.target_share < lf.low_share)
    Bad(g, "feedback.load_target_share", "must not be below feedback.load_low_share");
  if (lf.high_share > 0.0 && lf.high_share <= lf.target_share)
    Bad(g, "feedback.load_high_share", "must be above feedback.load_target_share (or 0)");
  if (g.kind == GaitKind::kClimb && g.stance_segment != RimSegment::kToe) {
    Bad(g, "stance.segment", "the climb needs toe stance");
  }
  const GaitLimits& l = g.limits;
  for (const auto* r : {&l.stand_height_m, &l.swing_height_m, &l.stair_rise_m, &l.stair_run_m}) {
    if ((*r)[0] > (*r)[1]) Bad(g, "limits", "every range needs [lo, hi] with lo <= hi");
  }
}

// Throws ConfigError "<flag> <option>: outside the range [lo, hi] <unit> <why>" for gait g.
[[noreturn]] void RefuseOption(const Gait& g, const char* flag, double option, double lo, double hi,
                               const std::string& unit, const std::string& why) {
  std::ostringstream os;
  os << flag << " " << option << ": outside the range [" << lo << ", " << hi << "] " << unit << " "
     << why;
  throw ConfigError(g.source + ": gait '" + g.name + "': " + os.str());
}

// Refuses an option outside the range the gait was measured to work in, naming the option.
void CheckWithin(const Gait& g, double option, const std::array<double, 2>& range, const char* flag,
                 const char* what) {
  if (std::isnan(option) || (option >= range[0] - 1e-9 && option <= range[1] + 1e-9)) return;
  RefuseOption(
      g, flag, option, range[0], range[1], "m",
      std::string("in which ") + what + " was measured to work (limits in " + g.source + ")");
}

// Refuses an option outside the range of the gait key it overrides (the key's range as
// VisitGait states it for this gait), naming the option; keys this gait lacks are not checked.
void CheckOptionInKeyRange(const Gait& g, double option, const char* key, const char* flag) {
  if (std::isnan(option)) return;
  for (const ConfigFieldInfo& f : DescribeFields(g, VisitGait)) {
    if (f.path != key || (option >= f.min && option <= f.max)) continue;
    RefuseOption(g, flag, option, f.min, f.max, f.unit,
                 std::string("of ") + key + " for this gait");
  }
}

Gait GaitFromReader(const ConfigReader& cfg, const std::string& source,
                    const GaitOptions& options) {
  Gait g;
  g.source = source;
  LoadVisitor loader(cfg);
  VisitGait(loader, g);
  // Defaults that are other fields: the hind legs as the front legs.
  if (!loader.Has("stance.segment_hind")) g.stance_segment_hind = g.stance_segment;
  if (!loader.Has("swing.touchdown_height_hind_m"))
    g.swing.touchdown_height_hind_m = g.swing.touchdown_height_m;
  if (!loader.Has("feedback.load_stance_from_hind"))
    g.load_feedback.stance_from_hind = g.load_feedback.stance_from;
  if (!loader.Has("feedback.load_stance_to_hind"))
    g.load_feedback.stance_to_hind = g.load_feedback.stance_to;
  loader.Finish();
  CheckGaitFileRules(g);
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
  CheckOptionInKeyRange(g, options.speed_mps, "motion.speed_mps", "--speed");
  CheckWithin(g, options.stand_height_m, g.limits.stand_height_m, "--stand-height", "this gait");
  CheckWithin(g, options.swing_height_m, g.limits.swing_height_m, "--swing-height", "this gait");
  CheckWithin(g, options.stair_height_m, g.limits.stair_rise_m, "--stair-height", "the climb");
  CheckWithin(g, options.stair_depth_m, g.limits.stair_run_m, "--stair-depth", "the climb");
  g.source += " (with options)";
  ValidateGait(g);
  return g;
}

}  // namespace

void VisitGait(ConfigVisitor& v, Gait& g) {
  v.Text({"name", "", "scenario name", kRequired}, g.name);
  v.Enum({"kind", "", "legged (stepping), wheel (rolling), climb (stairs) or transform", kRequired},
         g.kind,
         {{"legged", GaitKind::kLegged},
          {"wheel", GaitKind::kWheel},
          {"climb", GaitKind::kClimb},
          {"transform", GaitKind::kTransform},
          {"wheel_lift", GaitKind::kWheelLift}});
  // The transformation is planned for wheel speeds of 0.15-0.6 m/s (--speed included).
  const bool transform = g.kind == GaitKind::kTransform;
  v.Number(
      {"motion.speed_mps", "m/s", "commanded forward body speed (transform: 0.15-0.6)", kRequired},
      g.speed_mps, transform ? 0.15 : 0.0, transform ? 0.6 : 1.5);
  v.Number({"start.delay_s", "s", "stand still this long first"}, g.start_delay_s, 0.0, 5.0);
  v.Number({"start.ramp_s", "s", "blend from standing into the gait over this time"}, g.ramp_s, 0.1,
           5.0);
  v.Number({"start.stop_time_s", "s", "> 0: blend back to standing from this time; 0 = never"},
           g.stop_time_s, 0.0, 1.0e5);
  if (g.kind == GaitKind::kWheel || g.kind == GaitKind::kTransform ||
      g.kind == GaitKind::kWheelLift) {
    v.Angle({"wheel.theta_deg", "deg", "wheel mode: theta held (just above theta0)", kRequired},
            g.wheel_theta_rad, 17.0, 25.0);
    if (g.kind == GaitKind::kTransform) VisitTransform(v, g);
    if (g.kind == GaitKind::kWheelLift) VisitLift(v, g);
    return;
  }
  v.Number({"timing.period_s", "s", "cycle duration", kRequired}, g.period_s, 0.2, 10.0);
  v.Number({"timing.duty_factor", "", "stance fraction of the cycle", kRequired}, g.duty_factor,
           0.3, 0.95);
  v.Numbers(
      {"timing.phase_offset", "", "phase of each leg at t = 0, order LF, RF, RH, LH", kRequired},
      g.phase_offset.data(), kNumLegs, 0.0, 0.999999);
  v.Number({"motion.stand_height_m", "m", "hip height above the ground in stance", kRequired},
           g.stand_height_m, kStandHeightRangeM[0], kStandHeightRangeM[1]);
  v.Number({"motion.swing_height_m", "m", "clearance of the stance point in swing", kRequired},
           g.swing_height_m, kSwingHeightRangeM[0], kSwingHeightRangeM[1]);
  v.Number({"motion.body_sway_m", "m", "four-beat walks: fore-aft body sway amplitude"},
           g.body_sway_m, 0.0, 0.1);
  v.Enum({"stance.segment", "", "front legs stand on: toe, lower_L or lower_R", kRequired},
         g.stance_segment, kStanceSegments);
  v.Enum({"stance.segment_hind", "", "hind legs stand on (default: stance.segment)"},
         g.stance_segment_hind, kStanceSegments);
  if (g.stance_segment == RimSegment::kToe) {
    VisitToeSwing(v, g);
  } else {
    v.Angle({"stance.theta_deg", "deg", "lower-rim stance: theta at mid-stance", kRequired},
            g.stance_theta_rad, 30.0, 160.0);
  }
  if (g.kind == GaitKind::kLegged) VisitFeedback(v, g);
  if (g.kind == GaitKind::kClimb) VisitClimb(v, g);
  VisitLimits(v, g);
}

Gait LoadGait(const std::string& path, const GaitOptions& options) {
  return GaitFromReader(ConfigReader::FromFile(path), path, options);
}

Gait LoadGaitFromString(const std::string& yaml, const std::string& source,
                        const GaitOptions& options) {
  return GaitFromReader(ConfigReader::FromString(yaml, source), source, options);
}

}  // namespace legwheel::gaits
