// Gaits as data (OCS2 style): a Gait is a plain struct loaded from a YAML file in gaits/data/,
// validated at load, with the user's GaitOptions applied on top. Angles are radians here and
// degrees (keys *_deg) only in the files. Everything else about a gait (its per-leg joint
// trajectories) is derived from this struct by the free functions of gait_plan.hpp.
#pragma once

#include <array>
#include <limits>
#include <string>

#include "legwheel/config_schema.hpp"
#include "legwheel/gaits/command_source.hpp"
#include "legwheel/types.hpp"

namespace legwheel::gaits {

/// How the legs produce the motion.
enum class GaitKind : int {
  kLegged = 0,  ///< periodic stepping: stance on a toe or lower rim, swing through the air
  kWheel,       ///< wheel mode: theta held at ~theta0, every leg rotates beta continuously
  kClimb,       ///< stair climb: a static walk whose footholds are planned on the step tops
  kTransform,   ///< wheel mode, transformation to a legged gait and back, wheel mode again
  kWheelLift,   ///< wheel mode, stop, one leg lifted off the ground and put down, roll on
};
/// Name of a gait kind as written in gait files ("legged", "wheel", "climb", "transform").
const char* ToString(GaitKind kind);

/// The stair the climb is planned for (world frame {W}: x forward, z up, ground at z = 0).
struct StairGeometry {
  int num_steps = 3;         ///< number of steps
  double rise_m = 0.12;      ///< height of every step
  double depth_m = 0.3;      ///< run (tread depth) of every step but the top one
  double start_x_m = 0.8;    ///< x of the first riser in {W}; the body COM starts at x = 0
  double top_depth_m = 1.5;  ///< tread depth of the top step (landing)
  /// Terrain height at world x: 0 before the first riser, k * rise on the k-th tread.
  double HeightAt(double x_W_m) const;
  /// x of the riser (front face) of step k = 1..num_steps, m.
  double RiserX(int k) const { return start_x_m + (k - 1) * depth_m; }
};

/// Extra parameters of the climb gait.
struct ClimbParams {
  double edge_margin_m = 0.05;    ///< keep footholds at least this far behind a riser face
  double nosing_margin_m = 0.04;  ///< and this far in front of a tread's front edge
  double end_x_m = 0.0;           ///< 0: stop when all hips are well over the top tread
  double pitch_gain = 1.0;        ///< fraction of the stair slope the body pitches
  double foothold_tilt = 0.0;     ///< 0: footholds below the hips in {W}; 1: along body -z
  double stance_press_m = 0.0;    ///< toe targets this far below the tread in stance
  bool keep_com_inside = false;   ///< shift the body fore-aft to keep the COM over the support
  double com_margin_m = 0.04;     ///< ... by this margin along the body centre line
  /// Rim on the edge (the paper's climb, rim_climb_plan.cpp): a stop-and-shift sequence in
  /// which a leg lays an upper rim on each riser's nosing from above once its hip is within
  /// [-edge_before_m, +edge_after_m] of the riser (or takes the nosing on its rim in stance).
  bool rim_on_edge = false;
  double edge_before_m = 0.13;  ///< window of the hip x behind the riser face, m
  double edge_after_m = 0.06;   ///< ... and in front of it, m
  double edge_radius_m = 0.01;  ///< rounding radius of the simulated nosings, m
  /// Rim on the edge: a new toe foothold lies stride_m / 2 ahead of the hip, a swing takes
  /// swing_time_s, and a rim laid on a nosing from above keeps its contact normal within
  /// edge_normal_rad of the vertical (a rim met in stance: within 60 deg).
  double stride_m = 0.12;
  double swing_time_s = 1.0;
  double edge_normal_rad = 25.0 * M_PI / 180.0;
  /// Run the plan closed-loop on proprioception (climb_feedback.hpp): stances re-anchored
  /// where the legs touched down, swings aimed from the estimated body, the plan's clock slowed
  /// while the body lags or a leg waits for its touch-down.
  bool closed_loop = false;
};

/// The transform scenario (file section `transform:`): roll in wheel mode at motion.speed_mps,
/// slow to speed_mps and, still moving, open the linkages of all four legs together while they
/// roll on their rims (wheel rim -> upper R -> lower R -> toe), coming to rest in the legged
/// gait's standing pose; run that gait for legged_time_s; close the linkages again while
/// moving off (toe -> lower L -> upper L -> wheel rim) and roll on.
struct TransformParams {
  std::string legged_gait = "walk";  ///< gait file run between the transformations
  double speed_mps = 0.15;           ///< body speed at the start of opening / end of closing
  double wheel_time_s = 3.0;         ///< rolling at full speed before the first transformation
  double legged_time_s = 8.0;        ///< legged gait time (its start to its stop)
  double wheel_after_s = 4.0;        ///< rolling after the second transformation
  double contact_deg = 70.0;         ///< wheel contact |alpha| where opening starts / closing ends
  double accel_mps2 = 0.3;           ///< wheel speed changes at this rate
};

/// The wheel-lift scenario (file section `lift:`): roll in wheel mode, stop after whole wheel
/// turns, then the three other legs open and tilt so the body rises by height_m and the
/// support triangle contains the COM (the two legs beside the lifted one move their contacts
/// shift_m towards its end of the body), the lifted leg's wheel comes off the ground, is held,
/// put down again, and the robot rolls on.
struct LiftParams {
  int leg = 0;                ///< lifted leg (LF, RF, RH, LH = 0..3)
  double height_m = 0.03;     ///< body rise = wheel clearance of the lifted leg, m
  double shift_m = 0.05;      ///< contact shift of the two legs beside it, m
  double roll_time_s = 2.0;   ///< rolling at full speed before the stop (at least)
  double open_s = 1.5;        ///< opening (and closing) duration
  double hold_s = 2.0;        ///< held lifted
  double roll_after_s = 2.0;  ///< rolling at full speed after putting it down
  double accel_mps2 = 0.3;    ///< wheel speed changes at this rate
  /// Share of the closing after which the legs beside the lifted one are back at the rolling
  /// phase in beta (< 1: before the lifted wheel touches, their theta sagging under the load).
  double beta_return_fraction = 0.8;
};

/// Shape of a toe swing (legged gaits with toe stance; file section `swing:`), as fractions of
/// the swing duration. The defaults are the original profile: a cycloid fore-aft, smooth-step up
/// over the first 30 % and down over the last 30 %.
struct ToeSwingProfile {
  double lift_fraction = 0.3;  ///< toe rises (smooth step) to the apex over this fraction
  double land_fraction = 0.3;  ///< toe descends from the apex over this last fraction
  /// Touch-down approach: the last approach_fraction of the swing lowers the toe at constant,
  /// low vertical speed from approach_height_m to the ground, so a touch-down that comes early
  /// (body sag / pitch) is soft. 0: no approach phase.
  double approach_height_m = 0.0;
  double approach_fraction = 0.0;
  /// Fraction at the start (end) of the swing in which the toe keeps the stance's fore-aft
  /// velocity in the hip frame (world-stationary: it lifts / lands vertically).
  double lift_hold_fraction = 0.0;
  double land_hold_fraction = 0.0;
  /// Superpose the stance's backward motion (body speed) on the whole swing, so the fore-aft
  /// velocity is continuous at lift-off and touch-down (no forward scuff, vertical landing).
  bool match_ground_speed = false;
  /// Soft loading: the swing ends this far above the stance level and the toe is lowered onto
  /// the stance level over the first load_fraction of the stance, so a position-controlled leg
  /// that meets a sagging body early does not ram the ground (impact, bounce). Lift-off stays at
  /// the stance level.
  double touchdown_height_m = 0.0;
  /// Hind legs (RH, LH): the body pitches and sags more at the rear. A gait file that omits it
  /// gets touchdown_height_m; NaN also means touchdown_height_m.
  double touchdown_height_hind_m = 0.0;
  double load_fraction = 0.1;  ///< of the stance duration
};

/// Attitude feedback of a legged gait (file section `feedback:`; see
/// attitude_feedback.hpp): from the IMU's roll and pitch only. All gains 0: the open-loop plan.
struct AttitudeFeedback {
  /// Slope / lean: the stance points (toe or rim centres) move fore-aft by gain x stand height x
  /// tan(low-passed pitch), so the support stays under the COM's line of gravity when the body
  /// stands pitched.
  double foothold_pitch_gain = 0.0;
  /// ... of the pitch beyond this dead band (a level body's own pitching is left to the plan)
  double pitch_deadband_rad = 0.0;
  double filter_s = 1.0;      ///< time constant of the attitude low-pass, s
  double max_shift_m = 0.04;  ///< bound of the shift, m
  /// A leg standing on a lower rim keeps the upper rim of the same side at least this far above
  /// the lower rim's lowest point (along the body's vertical, m; or the plan's own clearance
  /// where that is less): its shift is reduced until it does. 0 = off.
  double min_rim_clearance_m = 0.0;
  /// Heading hold: with the yaw (low-passed over heading_filter_s) turned from its value at the
  /// start by more than heading_deadband_rad, the stance points' fore-aft excursion about
  /// foot_x is scaled by 1 -+ heading_gain x (the yaw beyond the dead band, rad) on the left /
  /// right legs (at most heading_max_scale): the outer side's legs push longer strides and the
  /// body turns back. 0 = off.
  double heading_gain = 0.0;
  double heading_deadband_rad = 0.05;
  double heading_filter_s = 0.5;
  double heading_max_scale = 0.2;
};

/// Per-leg load feedback of a legged gait (file section `feedback:`, keys load_*; see
/// load_feedback.hpp): from each leg's motor torques and encoders only. Extension rate 0: off.
struct LoadFeedback {
  /// A leg in planned stance whose vertical force is below low_share x the mean of the stance
  /// legs' forces extends along the body's vertical at up to this rate (proportional to the
  /// shortfall), m/s; 0 = off.
  double extend_rate_mps = 0.0;
  double low_share = 0.3;  ///< ... below this fraction of the stance legs' mean force
  /// ... and, once below it, keeps extending until it carries this fraction (>= low_share)
  double target_share = 0.3;
  double high_share = 0.0;       ///< above this multiple of the mean it shortens; 0 = never
  double max_extend_m = 0.025;   ///< bound of the extension, m
  double max_shorten_m = 0.015;  ///< bound of the shortening, m
  double stance_from = 0.2;      ///< regulated from this stance fraction (after the loading)
  double stance_to = 0.85;       ///< ... to this one (before the unloading)
  /// The hind legs' (RH, LH) window, where their load on level ground dips at other stance
  /// fractions than the front legs' (a gait file that omits them gets stance_from / stance_to).
  double stance_from_hind = 0.2;
  double stance_to_hind = 0.85;
  /// Late swing: a leg whose vertical force exceeds this already meets the ground and stops
  /// descending, N; 0 = off.
  double early_contact_n = 0.0;
  double early_from = 0.6;  ///< ... from this swing fraction on
  /// Swing: a leg whose vertical force exceeds this meets the ground in mid-swing (a bump it
  /// drags over) and lifts at swing_lift_rate_mps (at most max_shorten_m) for the rest of the
  /// swing; the lift carries into the stance. N; 0 = off.
  double swing_contact_n = 0.0;
  double swing_lift_rate_mps = 0.1;  ///< ... at this rate, m/s
  double swing_from = 0.1;           ///< ... between this swing fraction
  double swing_to = 0.9;             ///< ... and this one
  /// Swing strike: a leg whose ground force (the whole force's magnitude from its torques, not
  /// only its vertical part: a rim meeting a bump ahead is pushed back) exceeds this (from
  /// strike_from of the swing on)
  /// has met the ground in its path (a bump ahead of a swinging leg): its stance point stops
  /// where it is in the world (it moves back in the hip frame at the gait's speed, at most
  /// strike_max_shift_m behind the plan) and stops descending, for the rest of the swing; the
  /// fore-aft shift carries into the stance and fades in the next swing. N; 0 = off.
  double strike_contact_n = 0.0;
  double strike_from = 0.2;          ///< ... from this swing fraction on
  double strike_max_shift_m = 0.06;  ///< bound of the fore-aft shift, m
  double fade_fraction = 0.5;  ///< the offset returns to 0 over this first fraction of the swing
  double filter_s = 0.01;      ///< time constant of the force low-pass, s
  /// Levelling: every leg's offset gains level_pitch_gain x hip x sin(pitch) - level_roll_gain
  /// x hip y sin(roll) of the attitude's fast deviation (low-passed over level_filter_s) from its
  /// slow mean (over level_mean_s, the ground's own slope), beyond level_deadband_rad; 0 = off.
  double level_roll_gain = 0.0;
  double level_pitch_gain = 0.0;
  double level_deadband_rad = 0.05;
  double level_filter_s = 0.05;
  double level_mean_s = 2.0;
};

/// Height of the toe target of `leg` above the stance level at stance fraction u in [0, 1] (soft
/// loading of ToeSwingProfile; 0 when the leg's touch-down height is 0).
double StanceLoadOffset(const ToeSwingProfile& swing, int leg, double u);

/// The [min, max] ranges of the gait keys that have a `limits:` entry (motion.stand_height_m,
/// motion.swing_height_m, stairs.rise_m, stairs.depth_m), m: VisitGait states these keys with
/// them, and an unstated limit is the whole range of its key.
inline constexpr std::array<double, 2> kStandHeightRangeM{0.1, 0.36};
inline constexpr std::array<double, 2> kSwingHeightRangeM{0.005, 0.25};
inline constexpr std::array<double, 2> kStairRiseRangeM{0.02, 0.2};
inline constexpr std::array<double, 2> kStairRunRangeM{0.2, 1.0};

/// Ranges a gait was measured to work in (gait file section `limits:`, each [lo, hi]; a range
/// not stated is the whole range of its key). A user option outside them is refused at load,
/// naming the option and the range.
struct GaitLimits {
  std::array<double, 2> stand_height_m = kStandHeightRangeM;  ///< --stand-height
  std::array<double, 2> swing_height_m = kSwingHeightRangeM;  ///< --swing-height
  std::array<double, 2> stair_rise_m = kStairRiseRangeM;      ///< --stair-height (climb)
  std::array<double, 2> stair_run_m = kStairRunRangeM;        ///< --stair-depth (climb)
};

/// One gait, as read from a gait file (plus options). All lengths m, angles rad, times s.
struct Gait {
  std::string name;    ///< scenario name, e.g. "walk"
  std::string source;  ///< file it was read from (for error messages)
  GaitKind kind = GaitKind::kLegged;
  // Timing (legged and climb).
  double period_s = 1.0;     ///< cycle duration
  double duty_factor = 0.5;  ///< stance fraction of the cycle, (0, 1)
  /// Phase of each leg at t = 0 as a cycle fraction in [0, 1), leg order LF, RF, RH, LH.
  /// Within a cycle a leg is in stance for phase in [0, duty_factor), in swing after.
  std::array<double, kNumLegs> phase_offset{};
  // Motion.
  double speed_mps = 0.0;        ///< commanded forward body speed
  double stand_height_m = 0.25;  ///< hip height above the ground in stance
  double swing_height_m = 0.04;  ///< clearance of the stance point in swing
  double body_sway_m = 0.0;      ///< four-beat walks: fore-aft body sway amplitude
  ToeSwingProfile swing;         ///< toe stance: shape of the swing trajectory
  AttitudeFeedback feedback;     ///< legged: attitude feedback on the plan
  LoadFeedback load_feedback;    ///< legged: per-leg load feedback on the plan
  // Stance (legged and climb).
  RimSegment stance_segment = RimSegment::kToe;       ///< front legs: toe, lower_L or lower_R
  RimSegment stance_segment_hind = RimSegment::kToe;  ///< hind legs (default: as the front)
  double stance_theta_rad = 0.0;                      ///< lower-rim stance: theta at mid-stance
  double foot_x_m = 0.0;  ///< toe stance: x of the toe below the hip at mid-stance
  // Wheel mode.
  double wheel_theta_rad = 0.0;  ///< theta held in wheel mode (just above theta0)
  // Start and stop.
  double start_delay_s = 0.2;  ///< stand still this long first
  double ramp_s = 1.0;         ///< blend from the standing pose into the gait over this time
  double stop_time_s = 0.0;    ///< > 0: blend back to standing from this time, then Done()
  // Climb.
  StairGeometry stairs;
  ClimbParams climb;
  // Transform.
  TransformParams transform;
  LiftParams lift;
  GaitLimits limits;
};

/// Path of the gait file of `scenario`: <gait_dir>/<scenario>.yaml when `gait_dir` is not
/// empty, else <$LEGWHEEL_GAIT_DIR>/<scenario>.yaml when that environment variable is set, else
/// the installed <prefix>/share/legwheel/gaits/ next to this executable, else the source
/// tree's gaits/data/<scenario>.yaml.
std::string GaitFilePath(const std::string& scenario, const std::string& gait_dir = "");

/// Every key of a gait file with its range, unit and meaning (see config_schema.hpp). Which
/// keys exist depends on the visited kind and stance segment (wheel: no timing, stance or swing;
/// lower-rim stance: stance.theta_deg instead of the toe swing; climb: stairs and climb).
void VisitGait(ConfigVisitor& v, Gait& gait);

/// Loads and validates a gait file, then applies the options that are not NaN and validates
/// again. For the climb a speed override rescales the period (same stride, other cadence). Throws
/// ConfigError naming the file, the key and its allowed range on any missing, unknown or
/// out-of-range value, and naming the option when an override is out of range.
Gait LoadGait(const std::string& path, const GaitOptions& options = {});
/// Same, from YAML text; `source` names it in errors.
Gait LoadGaitFromString(const std::string& yaml, const std::string& source,
                        const GaitOptions& options = {});

/// Structural checks of a gait (also run by LoadGait after applying options): positive
/// period, duty in (0, 1), phases in [0, 1), heights and speeds in range. Throws ConfigError
/// naming the gait's source and the offending field.
void ValidateGait(const Gait& gait);

/// Stance segment of `leg` (front legs LF, RF: stance_segment; hind legs: stance_segment_hind).
RimSegment StanceSegment(const Gait& gait, int leg);

/// True when the schedule puts `leg` in stance at gait time t_s (legged and climb gaits).
bool ScheduledStance(const Gait& gait, int leg, double t_s);

/// Phase of `leg` at gait time t_s, a cycle fraction in [0, 1).
double LegPhase(const Gait& gait, int leg, double t_s);

/// Blend weight in [0, 1] of the gait against the standing pose at time t_s: 0 before
/// start_delay_s, a smooth (C1) ramp over ramp_s, 1 while running, and back to 0 over ramp_s
/// after stop_time_s (when > 0).
double GaitWeight(const Gait& gait, double t_s);

/// Integral of GaitWeight from 0 to t_s, s (distance travelled at unit commanded speed).
double GaitWeightIntegral(const Gait& gait, double t_s);

}  // namespace legwheel::gaits
