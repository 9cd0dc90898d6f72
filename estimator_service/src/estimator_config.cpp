// Loading and validation of EstimatorConfig (config/estimator.yaml): every key once, in
// VisitEstimatorConfig; the rules between fields in ValidateEstimatorConfig.
#include <cmath>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"

namespace legwheel {

void VisitEstimatorConfig(ConfigVisitor& v, EstimatorConfig& c) {
  v.Number({"sample_period_s", "s", "nominal dt of the 1 kHz sample stream"}, c.sample_period_s,
           1e-5, 0.1);
  ObserverConfig& o = c.observer;
  v.Number({"observer.cutoff_hz", "Hz", "GMO cut-off, lambda = 2 pi f (localisation channel)"},
           o.cutoff_hz, 0.1, 500.0);
  v.Number({"observer.detector_cutoff_hz", "Hz",
            "cut-off of the detector channel (same momentum, faster); 0 = cutoff_hz"},
           o.detector_cutoff_hz, 0.0, 500.0);
  v.Number({"observer.warmup_time_constants", "",
            "status kEstimateWarmUp for this many 1/lambda after a reset"},
           o.warmup_time_constants, 0.0, 100.0);
  v.Number({"velocity.encoder_noise_rad", "rad", "encoder-velocity Kalman filter: angle noise std"},
           c.velocity.encoder_noise_rad, 1e-7, 0.1);
  v.Number({"velocity.accel_noise_radps2", "rad/s^2",
            "encoder-velocity Kalman filter: white angular acceleration"},
           c.velocity.accel_noise_radps2, 1e-3, 1e6);
  v.Number({"attitude.time_constant_s", "s",
            "roll/pitch complementary filter; 0 = the measured attitude"},
           c.attitude.time_constant_s, 0.0, 10.0);
  DetectorConfig& d = c.detector;
  v.Enum({"detector.mode", "", "contact-state detector: paper eq. 12 or the final HMM"}, d.mode,
         {{"paper", DetectorMode::kPaper}, {"final", DetectorMode::kFinal}});
  v.Number({"detector.eps_tau_beta_nm", "N m", "paper detector: eps_tau on |tau_beta|"},
           d.eps_tau_beta_nm, 1e-6, 1e3);
  v.Number({"detector.eps_force_n", "N", "paper detector: eps_F on |F_Rm|"}, d.eps_force_n, 1e-6,
           1e4);
  v.Number({"detector.min_drm_dtheta_m", "m/rad",
            "|dR_m/dtheta| floor: below it F_Rm is undefined and the theta row is scaled with it"},
           d.min_drm_dtheta_m, 1e-6, 1.0);
  v.Number({"detector.final_eps_tau_beta_nm", "N m",
            "final detector: tau_beta normalisation; 0 = eps_tau_beta_nm"},
           d.final_eps_tau_beta_nm, 0.0, 1e3);
  v.Number(
      {"detector.final_eps_force_n", "N", "final detector: F_Rm normalisation; 0 = eps_force_n"},
      d.final_eps_force_n, 0.0, 1e4);
  v.Bool({"detector.score_euclidean", "",
          "final detector: score sqrt(a^2 + b^2) of the normalised wrench instead of max(a, b)"},
         d.score_euclidean);
  v.Number({"detector.score_slope", "", "final detector: log-likelihood ratio slope * (s - s_ref)"},
           d.score_slope, 1e-3, 1e3);
  v.Number({"detector.exit_score", "",
            "final detector: s_ref in stance (1 in swing); > 1 ends stances early"},
           d.exit_score, 0.01, 3.0);
  v.Number({"detector.p_touchdown", "", "final detector: P(swing -> stance) per sample"},
           d.p_touchdown, 1e-9, 0.5);
  v.Number({"detector.p_liftoff", "", "final detector: P(stance -> swing) per sample"}, d.p_liftoff,
           1e-9, 0.5);
  v.Number({"detector.p_enter", "", "enter stance when P(stance) > p_enter"}, d.p_enter, 0.01,
           0.99);
  v.Number({"detector.p_exit", "", "leave stance when P(stance) < p_exit (< p_enter)"}, d.p_exit,
           0.01, 0.99);
  v.Number({"detector.min_stance_s", "s", "minimum dwell in stance before lift-off"},
           d.min_stance_s, 0.0, 1.0);
  v.Number({"detector.min_swing_s", "s", "minimum dwell in swing before touchdown"}, d.min_swing_s,
           0.0, 1.0);
  v.Number({"detector.lead_gain", "",
            "final detector: lag compensation of the wrench in stance; 0 = off"},
           d.lead_gain, 0.0, 2.0);
  v.Number({"detector.lead_gain_swing", "",
            "final detector: lag compensation of the wrench in swing; 0 = off"},
           d.lead_gain_swing, 0.0, 2.0);
  v.Number({"detector.stop_weight_fraction", "",
            "wheel-mode fallback at the theta0 stop: stance when w_body F_z > fraction m g; 0 = "
            "off"},
           d.stop_weight_fraction, 0.0, 2.0);
  v.Angle({"detector.stop_theta_tol_deg", "deg",
           "wheel-mode fallback: legs with theta <= theta0 + this are at the stop"},
          d.stop_theta_tol_rad, 0.0, 10.0);
  v.Number({"detector.stop_height_band_m", "m",
            "wheel-mode fallback: lowest tyre point within this of the lowest of all legs"},
           d.stop_height_band_m, 0.0, 0.2);
  v.Number({"detector.stop_min_force_n", "N",
            "wheel-mode fallback: the leg's share of the body wrench exceeds this vertical force"},
           d.stop_min_force_n, -1000.0, 1000.0);
  v.Angle({"detector.stop_on_tol_deg", "deg",
           "wheel-mode fallback: theta above theta0 + this is held off the stop by the motors "
           "(<= stop_theta_tol_deg)"},
          d.stop_on_tol_rad, 0.0, 10.0);
  v.Number({"detector.stop_theta_row_min_m", "m/rad",
            "wheel-mode fallback: off the stop, the torque detector decides where the lowest "
            "tyre point's |dz/dtheta| is at least this"},
           d.stop_theta_row_min_m, 0.0, 1.0);
  v.Number({"detector.stop_theta_row_weight", "",
            "wheel-mode fallback: weight of the theta rows of legs held off the stop in the "
            "split of the body wrench, relative to the beta rows; 0 = left out"},
           d.stop_theta_row_weight, 0.0, 100.0);
  v.Number({"detector.stop_activity_min_nm", "N m",
            "wheel-mode fallback: a leg off the stop needs this joint-row activity (norm of "
            "(tau_theta, tau_beta), each averaged with its sign) to be held in stance by its "
            "share; 0 = no condition"},
           d.stop_activity_min_nm, 0.0, 100.0);
  v.Number({"detector.stop_activity_window_s", "s",
            "wheel-mode fallback: moving-average window of the joint rows for the activity (at "
            "most 128 samples)"},
           d.stop_activity_window_s, 0.001, 0.5);
  v.Number({"detector.stop_low_band_m", "m",
            "wheel-mode fallback: a leg with a positive share whose lowest tyre point is within "
            "this of the lowest of all legs is in stance (lightly loaded); 0 = off"},
           d.stop_low_band_m, 0.0, 0.2);
  v.Number({"detector.stop_low_activity_min_nm", "N m",
            "wheel-mode fallback: joint-row activity a leg off the stop at the lowest level "
            "needs"},
           d.stop_low_activity_min_nm, 0.0, 100.0);
  v.Number({"detector.stop_enter_score", "",
            "final detector, a leg at the theta0 stop (fallback on): HMM score reference in "
            "swing, instead of 1; 0 = as off the stop"},
           d.stop_enter_score, 0.0, 3.0);
  v.Number({"detector.stop_exit_score", "",
            "final detector, a leg at the theta0 stop (fallback on): HMM score reference in "
            "stance, instead of exit_score; 0 = as off the stop"},
           d.stop_exit_score, 0.0, 3.0);
  LocalisationConfig& l = c.localisation;
  v.Bool({"localisation.enabled", "", "contact point localisation (eqs. 13-18) on or off"},
         l.enabled);
  v.Enum({"localisation.search", "", "grid search: fast (meet-in-the-middle) or brute (paper)"},
         l.search, {{"fast", SearchMode::kFast}, {"brute", SearchMode::kBruteForce}});
  v.Angle({"localisation.grid_step_deg", "deg", "candidate spacing on the rims (paper: 5 deg)"},
          l.grid_step_rad, 1.5, 45.0);
  v.Angle(
      {"localisation.upper_rim_max_deg", "deg", "|alpha| limit of candidates on the upper rims"},
      l.upper_rim_max_rad, 0.0, 180.0);
  v.Number({"localisation.roll_torque_weight", "", "w_roll of W = diag(1, 1, w_roll, w_pitch)"},
           l.roll_torque_weight, 1e-6, 1e6);
  v.Number({"localisation.pitch_torque_weight", "", "w_pitch of W = diag(1, 1, w_roll, w_pitch)"},
           l.pitch_torque_weight, 1e-6, 1e6);
  v.Number({"localisation.min_jacobian_cond", "",
            "skip candidates with sigma_min / sigma_max(J_p) below this"},
           l.min_jacobian_cond, 0.0, 0.5);
  v.Number({"localisation.tangential_force_weight", "1/N^2",
            "+ kappa F_t^2 per stance leg (force along the surface); 0 = the paper's cost"},
           l.tangential_force_weight, 0.0, 100.0);
  v.Number({"localisation.height_weight", "N^2/m^2",
            "+ kappa_h min(max(0, z - z_lowest), cap)^2 per leg, z along the ground normal; "
            "0 = off (paper)"},
           l.height_weight, 0.0, 1e9);
  v.Number({"localisation.height_cap_m", "m", "heights above this cost the same as this"},
           l.height_cap_m, 1e-4, 1.0);
  v.Number({"localisation.ground_time_constant_s", "s",
            "forgetting of the ground plane through the loaded legs' tyre points; 0 = flat"},
           l.ground_time_constant_s, 0.0, 100.0);
  v.Number({"localisation.continuity_weight", "N^2/m^2",
            "+ kappa_p min(|p - p_prev|, cap)^2 per leg; 0 = off (paper)"},
           l.continuity_weight, 0.0, 1e9);
  v.Number({"localisation.continuity_cap_m", "m", "jumps longer than this cost the same"},
           l.continuity_cap_m, 1e-4, 1.0);
  v.Number({"localisation.still_weight", "N^2/m^2",
            "+ kappa_s min(|e|, cap)^2 per leg, e: displacement of the candidate's material "
            "point over the window; 0 = off (paper)"},
           l.still_weight, 0.0, 1e12);
  v.Number({"localisation.still_cap_m", "m", "displacements longer than this cost the same"},
           l.still_cap_m, 1e-5, 1.0);
  v.Number({"localisation.still_window_s", "s",
            "window of the stillness prior's displacement (with still_average_s below 0.512 s at 1 "
            "kHz)"},
           l.still_window_s, 0.001, 0.5);
  v.Number({"localisation.still_average_s", "s",
            "each end of the stillness window: the mean of the angles over this long"},
           l.still_average_s, 0.001, 0.5);
  v.Number({"localisation.still_force_n", "N",
            "the stillness term scales with the leg's last contact force below this"},
           l.still_force_n, 0.01, 1000.0);
  v.Number({"localisation.still_rolling_tol_m", "m",
            "the stillness term fades as 1 / (1 + (d / this)^2), d: a rolling rim's "
            "second-order displacement over the window"},
           l.still_rolling_tol_m, 1e-6, 1.0);
  v.Number({"localisation.friction_cone_mu", "",
            "candidates must push into the leg within this friction cone; 0 = off (paper)"},
           l.friction_cone_mu, 0.0, 100.0);
  v.Bool({"localisation.refine", "", "continuous refinement of alpha after the grid search"},
         l.refine);
  v.Int({"localisation.refine_iterations", "", "Levenberg-Marquardt iterations (max)"},
        l.refine_iterations, 0, 50);
  v.Bool({"localisation.stop_point_from_geometry", "",
          "legs at the theta0 stop: lowest tyre point and least-squares forces (false: paper)"},
         l.stop_point_from_geometry);
  InputLimits& m = c.limits;
  v.Number({"limits.max_abs_torque_nm", "N m", "samples with a larger motor torque are rejected"},
           m.max_abs_torque_nm, 1e-3, 1e4);
  v.Number({"limits.max_abs_gyro_radps", "rad/s", "samples with a larger gyro rate are rejected"},
           m.max_abs_gyro_radps, 1e-3, 1e4);
  v.Number(
      {"limits.max_abs_accel_mps2", "m/s^2", "samples with a larger acceleration are rejected"},
      m.max_abs_accel_mps2, 1e-3, 1e5);
  v.Number({"limits.max_stamp_gap_s", "s", "a larger jump of stamp_s resets the observer"},
           m.max_stamp_gap_s, 1e-4, 10.0);
  AdaptationConfig& a = c.adaptation;
  v.Bool({"adaptation.enabled", "", "online noise and payload estimates (final detector only)"},
         a.enabled);
  v.Number({"adaptation.noise_time_constant_s", "s", "averaging of the encoder noise variance"},
           a.noise_time_constant_s, 0.01, 100.0);
  v.Number({"adaptation.noise_dead_band", "",
            "noise scale s = max(1, k / band), k = estimated / nominal encoder noise"},
           a.noise_dead_band, 1.0, 3.0);
  v.Number({"adaptation.noise_max_scale", "", "s is clamped to [1, this]"}, a.noise_max_scale, 1.0,
           10.0);
  v.Number({"adaptation.threshold_exponent", "", "final detector thresholds times s^this"},
           a.threshold_exponent, 0.0, 2.0);
  v.Bool({"adaptation.schedule_velocity_filter", "",
          "velocity filter gains for sigma_z = s x velocity.encoder_noise_rad"},
         a.schedule_velocity_filter);
  v.Number({"adaptation.mass_time_constant_s", "s", "averaging of the payload estimate"},
           a.mass_time_constant_s, 0.01, 100.0);
  v.Number({"adaptation.mass_min_time_s", "s", "stance time before the payload estimate is used"},
           a.mass_min_time_s, 0.0, 100.0);
  v.Number({"adaptation.mass_dead_band_kg", "kg",
            "|payload| below this is zero (and this much is taken off above it)"},
           a.mass_dead_band_kg, 0.0, 100.0);
  v.Number({"adaptation.mass_max_kg", "kg", "|payload| clamp"}, a.mass_max_kg, 0.0, 100.0);
  v.Number({"adaptation.mass_force_away_m", "m",
            "payload balance: a leg localised further than this from its lowest tyre point counts "
            "its force at the localised contact; 0 = always at the lowest point"},
           a.mass_force_away_m, 0.0, 1.0);
  v.Number({"adaptation.payload_inertia_fraction", "",
            "payload roll/pitch inertia as a fraction of dm / m_body I_body (0: point mass)"},
           a.payload_inertia_fraction, 0.0, 2.0);
}

namespace {

void Require(bool ok, const std::string& source, const std::string& what) {
  if (!ok) throw ConfigError(source + ": " + what);
}

// The rules between fields (the ranges of single fields are in VisitEstimatorConfig).
void CheckCrossFieldRules(const EstimatorConfig& c, const std::string& source) {
  const double lambda_dt = 2.0 * M_PI * c.observer.cutoff_hz * c.sample_period_s;
  Require(lambda_dt < 2.0, source,
          "observer.cutoff_hz too high for sample_period_s (lambda dt must be < 2)");
  Require(2.0 * M_PI * c.observer.detector_cutoff_hz * c.sample_period_s < 2.0, source,
          "observer.detector_cutoff_hz too high for sample_period_s (lambda dt must be < 2)");
  Require(std::lround(c.detector.stop_activity_window_s / c.sample_period_s) <=
              kMaxStopActivityWindowSamples,
          source,
          "detector.stop_activity_window_s too long for sample_period_s (at most " +
              std::to_string(kMaxStopActivityWindowSamples) + " samples)");
  Require(std::lround(c.localisation.still_window_s / c.sample_period_s) +
                  std::lround(c.localisation.still_average_s / c.sample_period_s) <
              kMaxStillWindowSamples,
          source,
          "localisation.still_window_s + still_average_s too long for sample_period_s (at most " +
              std::to_string(kMaxStillWindowSamples - 1) + " samples)");
  Require(c.detector.p_exit < c.detector.p_enter, source,
          "detector.p_exit must be < detector.p_enter");
}

EstimatorConfig FromReader(const ConfigReader& r) {
  const EstimatorConfig c = LoadWithVisitor<EstimatorConfig>(r, VisitEstimatorConfig);
  CheckCrossFieldRules(c, r.source());
  return c;
}

}  // namespace

void ValidateEstimatorConfig(const EstimatorConfig& c) {
  CheckRanges(c, VisitEstimatorConfig, "estimator config");
  CheckCrossFieldRules(c, "estimator config");
}

EstimatorConfig LoadEstimatorConfig(const std::string& path) {
  return FromReader(ConfigReader::FromFile(path));
}

EstimatorConfig LoadEstimatorConfigFromString(const std::string& yaml, const std::string& source) {
  return FromReader(ConfigReader::FromString(yaml, source));
}

}  // namespace legwheel
