// Loading and validation of EstimatorConfig (config/estimator.yaml).
#include <cmath>
#include <string>
#include <vector>

#include "adaptation_config.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"

namespace legwheel {
namespace {

EstimatorConfig FromReader(const ConfigReader& r) {
  std::vector<std::string> known = {"sample_period_s",
                                    "observer.cutoff_hz",
                                    "observer.detector_cutoff_hz",
                                    "observer.warmup_time_constants",
                                    "velocity.encoder_noise_rad",
                                    "velocity.accel_noise_radps2",
                                    "attitude.time_constant_s",
                                    "detector.mode",
                                    "detector.eps_tau_beta_nm",
                                    "detector.eps_force_n",
                                    "detector.min_drm_dtheta_m",
                                    "detector.score_slope",
                                    "detector.exit_score",
                                    "detector.p_touchdown",
                                    "detector.p_liftoff",
                                    "detector.p_enter",
                                    "detector.p_exit",
                                    "detector.min_stance_s",
                                    "detector.min_swing_s",
                                    "detector.final_eps_tau_beta_nm",
                                    "detector.final_eps_force_n",
                                    "detector.lead_gain",
                                    "detector.lead_gain_swing",
                                    "detector.score_euclidean",
                                    "detector.stop_weight_fraction",
                                    "detector.stop_theta_tol_deg",
                                    "detector.stop_height_band_m",
                                    "localisation.enabled",
                                    "localisation.search",
                                    "localisation.grid_step_deg",
                                    "localisation.upper_rim_max_deg",
                                    "localisation.roll_torque_weight",
                                    "localisation.pitch_torque_weight",
                                    "localisation.min_jacobian_cond",
                                    "localisation.friction_cone_mu",
                                    "localisation.tangential_force_weight",
                                    "localisation.height_weight",
                                    "localisation.continuity_weight",
                                    "localisation.continuity_cap_m",
                                    "localisation.refine",
                                    "localisation.refine_iterations",
                                    "localisation.stop_point_from_geometry",
                                    "limits.max_abs_torque_nm",
                                    "limits.max_abs_gyro_radps",
                                    "limits.max_abs_accel_mps2",
                                    "limits.max_stamp_gap_s"};
  known.insert(known.end(), AdaptationKeys().begin(), AdaptationKeys().end());
  r.RejectUnknownKeys(known);
  EstimatorConfig c;
  c.sample_period_s = r.Number("sample_period_s", 1e-5, 0.1, c.sample_period_s);
  c.observer.cutoff_hz = r.Number("observer.cutoff_hz", 0.1, 500.0, c.observer.cutoff_hz);
  c.observer.detector_cutoff_hz =
      r.Number("observer.detector_cutoff_hz", 0.0, 500.0, c.observer.detector_cutoff_hz);
  c.observer.warmup_time_constants =
      r.Number("observer.warmup_time_constants", 0.0, 100.0, c.observer.warmup_time_constants);
  c.velocity.encoder_noise_rad =
      r.Number("velocity.encoder_noise_rad", 1e-7, 0.1, c.velocity.encoder_noise_rad);
  c.velocity.accel_noise_radps2 =
      r.Number("velocity.accel_noise_radps2", 1e-3, 1e6, c.velocity.accel_noise_radps2);
  c.attitude.time_constant_s =
      r.Number("attitude.time_constant_s", 0.0, 10.0, c.attitude.time_constant_s);
  const std::string mode = r.String("detector.mode", {"paper", "final"}, "final");
  c.detector.mode = mode == "paper" ? DetectorMode::kPaper : DetectorMode::kFinal;
  auto& d = c.detector;
  d.eps_tau_beta_nm = r.Number("detector.eps_tau_beta_nm", 1e-6, 1e3, d.eps_tau_beta_nm);
  d.eps_force_n = r.Number("detector.eps_force_n", 1e-6, 1e4, d.eps_force_n);
  d.min_drm_dtheta_m = r.Number("detector.min_drm_dtheta_m", 1e-6, 1.0, d.min_drm_dtheta_m);
  d.score_slope = r.Number("detector.score_slope", 1e-3, 1e3, d.score_slope);
  d.exit_score = r.Number("detector.exit_score", 0.01, 3.0, d.exit_score);
  d.p_touchdown = r.Number("detector.p_touchdown", 1e-9, 0.5, d.p_touchdown);
  d.p_liftoff = r.Number("detector.p_liftoff", 1e-9, 0.5, d.p_liftoff);
  d.p_enter = r.Number("detector.p_enter", 0.01, 0.99, d.p_enter);
  d.p_exit = r.Number("detector.p_exit", 0.01, 0.99, d.p_exit);
  d.min_stance_s = r.Number("detector.min_stance_s", 0.0, 1.0, d.min_stance_s);
  d.min_swing_s = r.Number("detector.min_swing_s", 0.0, 1.0, d.min_swing_s);
  d.final_eps_tau_beta_nm =
      r.Number("detector.final_eps_tau_beta_nm", 0.0, 1e3, d.final_eps_tau_beta_nm);
  d.final_eps_force_n = r.Number("detector.final_eps_force_n", 0.0, 1e4, d.final_eps_force_n);
  d.lead_gain = r.Number("detector.lead_gain", 0.0, 2.0, d.lead_gain);
  d.lead_gain_swing = r.Number("detector.lead_gain_swing", 0.0, 2.0, d.lead_gain_swing);
  d.score_euclidean = r.Bool("detector.score_euclidean", d.score_euclidean);
  d.stop_weight_fraction =
      r.Number("detector.stop_weight_fraction", 0.0, 2.0, d.stop_weight_fraction);
  d.stop_theta_tol_deg = r.Number("detector.stop_theta_tol_deg", 0.0, 10.0, d.stop_theta_tol_deg);
  d.stop_height_band_m = r.Number("detector.stop_height_band_m", 0.0, 0.2, d.stop_height_band_m);
  auto& l = c.localisation;
  l.enabled = r.Bool("localisation.enabled", l.enabled);
  const std::string search = r.String("localisation.search", {"fast", "brute"}, "fast");
  l.search = search == "brute" ? SearchMode::kBruteForce : SearchMode::kFast;
  l.grid_step_deg = r.Number("localisation.grid_step_deg", 1.5, 45.0, l.grid_step_deg);
  l.upper_rim_max_deg = r.Number("localisation.upper_rim_max_deg", 0.0, 180.0, l.upper_rim_max_deg);
  l.roll_torque_weight =
      r.Number("localisation.roll_torque_weight", 1e-6, 1e6, l.roll_torque_weight);
  l.pitch_torque_weight =
      r.Number("localisation.pitch_torque_weight", 1e-6, 1e6, l.pitch_torque_weight);
  l.min_jacobian_cond = r.Number("localisation.min_jacobian_cond", 0.0, 0.5, l.min_jacobian_cond);
  l.friction_cone_mu = r.Number("localisation.friction_cone_mu", 0.0, 100.0, l.friction_cone_mu);
  l.tangential_force_weight =
      r.Number("localisation.tangential_force_weight", 0.0, 100.0, l.tangential_force_weight);
  l.height_weight = r.Number("localisation.height_weight", 0.0, 1e9, l.height_weight);
  l.continuity_weight = r.Number("localisation.continuity_weight", 0.0, 1e9, l.continuity_weight);
  l.continuity_cap_m = r.Number("localisation.continuity_cap_m", 1e-4, 1.0, l.continuity_cap_m);
  l.refine = r.Bool("localisation.refine", l.refine);
  l.stop_point_from_geometry =
      r.Bool("localisation.stop_point_from_geometry", l.stop_point_from_geometry);
  l.refine_iterations =
      static_cast<int>(r.Integer("localisation.refine_iterations", 0, 50, l.refine_iterations));
  auto& m = c.limits;
  m.max_abs_torque_nm = r.Number("limits.max_abs_torque_nm", 1e-3, 1e4, m.max_abs_torque_nm);
  m.max_abs_gyro_radps = r.Number("limits.max_abs_gyro_radps", 1e-3, 1e4, m.max_abs_gyro_radps);
  m.max_abs_accel_mps2 = r.Number("limits.max_abs_accel_mps2", 1e-3, 1e5, m.max_abs_accel_mps2);
  m.max_stamp_gap_s = r.Number("limits.max_stamp_gap_s", 1e-4, 10.0, m.max_stamp_gap_s);
  c.adaptation = ReadAdaptationConfig(r);
  ValidateEstimatorConfig(c);
  return c;
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("estimator config: " + what);
}

}  // namespace

void ValidateEstimatorConfig(const EstimatorConfig& c) {
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(finite_pos(c.sample_period_s), "sample_period_s must be > 0");
  Require(finite_pos(c.observer.cutoff_hz), "observer.cutoff_hz must be > 0");
  Require(2.0 * M_PI * c.observer.cutoff_hz * c.sample_period_s < 2.0,
          "observer.cutoff_hz too high for sample_period_s (lambda dt must be < 2)");
  Require(c.observer.detector_cutoff_hz >= 0.0 &&
              2.0 * M_PI * c.observer.detector_cutoff_hz * c.sample_period_s < 2.0,
          "observer.detector_cutoff_hz must be >= 0 and lambda dt < 2");
  Require(c.observer.warmup_time_constants >= 0.0, "observer.warmup_time_constants must be >= 0");
  Require(finite_pos(c.velocity.encoder_noise_rad), "velocity.encoder_noise_rad must be > 0");
  Require(finite_pos(c.velocity.accel_noise_radps2), "velocity.accel_noise_radps2 must be > 0");
  Require(c.attitude.time_constant_s >= 0.0, "attitude.time_constant_s must be >= 0");
  const auto& d = c.detector;
  Require(finite_pos(d.eps_tau_beta_nm) && finite_pos(d.eps_force_n),
          "detector thresholds must be > 0");
  Require(finite_pos(d.min_drm_dtheta_m), "detector.min_drm_dtheta_m must be > 0");
  Require(d.p_exit < d.p_enter, "detector.p_exit must be < detector.p_enter");
  Require(d.p_touchdown > 0.0 && d.p_touchdown < 1.0 && d.p_liftoff > 0.0 && d.p_liftoff < 1.0,
          "detector transition probabilities must be in (0, 1)");
  Require(d.min_stance_s >= 0.0 && d.min_swing_s >= 0.0, "detector dwell times must be >= 0");
  Require(d.final_eps_tau_beta_nm >= 0.0 && d.final_eps_force_n >= 0.0,
          "detector.final_eps_* must be >= 0 (0 = the paper thresholds)");
  Require(d.lead_gain >= 0.0 && d.lead_gain <= 2.0 && d.lead_gain_swing >= 0.0 &&
              d.lead_gain_swing <= 2.0,
          "detector.lead_gain and lead_gain_swing must be in [0, 2]");
  Require(d.stop_weight_fraction >= 0.0 && d.stop_weight_fraction <= 2.0,
          "detector.stop_weight_fraction must be in [0, 2] (0 = off)");
  Require(d.stop_theta_tol_deg >= 0.0 && d.stop_theta_tol_deg <= 10.0,
          "detector.stop_theta_tol_deg must be in [0, 10]");
  Require(d.stop_height_band_m >= 0.0 && d.stop_height_band_m <= 0.2,
          "detector.stop_height_band_m must be in [0, 0.2]");
  const auto& l = c.localisation;
  Require(l.grid_step_deg >= 1.5 && l.grid_step_deg <= 45.0,
          "localisation.grid_step_deg must be in [1.5, 45]");
  Require(finite_pos(l.roll_torque_weight), "localisation.roll_torque_weight must be > 0");
  Require(finite_pos(l.pitch_torque_weight), "localisation.pitch_torque_weight must be > 0");
  Require(l.min_jacobian_cond >= 0.0 && l.min_jacobian_cond < 1.0,
          "localisation.min_jacobian_cond must be in [0, 1)");
  Require(l.friction_cone_mu >= 0.0, "localisation.friction_cone_mu must be >= 0");
  Require(l.refine_iterations >= 0, "localisation.refine_iterations must be >= 0");
  ValidateAdaptationConfig(c.adaptation, Require);
}

EstimatorConfig LoadEstimatorConfig(const std::string& path) {
  return FromReader(ConfigReader::FromFile(path));
}

EstimatorConfig LoadEstimatorConfigFromString(const std::string& yaml, const std::string& source) {
  return FromReader(ConfigReader::FromString(yaml, source));
}

}  // namespace legwheel
