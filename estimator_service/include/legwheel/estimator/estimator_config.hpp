// Everything the estimator reads from config/estimator.yaml: plain structs whose member
// initialisers are the shipped values (tests/unit/estimator/estimator_config_test.cpp checks
// them against the file), and VisitEstimatorConfig, the one place each key, range, unit and
// meaning is written (loader, validator, docs/config.md). SI units; angles in radians (*_rad
// fields, *_deg keys in the file).
#pragma once

#include <string>

#include "legwheel/config_schema.hpp"
#include "legwheel/estimator/adaptation.hpp"
#include "legwheel/sample_validation.hpp"
#include "legwheel/units.hpp"

namespace legwheel {

/// Which contact-state detector produces LegEstimate::state.
enum class DetectorMode : int {
  kPaper = 0,  ///< paper eq. (12): bare thresholds on |tau_beta| and |F_Rm|, no memory
  kFinal = 1,  ///< default: two-state HMM (Bayes filter) on the same normalised wrench, with
               ///< hysteresis and minimum dwell times; also gives P(stance)
};

/// Which search over the 5 deg candidate grid (paper eq. 18).
enum class SearchMode : int {
  kBruteForce = 0,  ///< the paper's exhaustive search, N^|C| evaluations (reference)
  kFast = 1,        ///< exact search of the same grid (branch and bound), same minimiser
};

/// Discrete generalized momentum observer (paper eq. 11, sign corrected).
struct ObserverConfig {
  double cutoff_hz = 30.0;  ///< lambda = 2 pi cutoff_hz, rad/s
  /// Cut-off of a second observer channel (same p, h) whose leg wrenches feed the contact
  /// detectors: a faster channel shortens the detection lag at touchdown/lift-off while the
  /// localisation keeps the smoother cutoff_hz channel. 0 = use cutoff_hz for both.
  double detector_cutoff_hz = 55.0;
  double warmup_time_constants = 5.0;  ///< kEstimateWarmUp for this many 1/lambda after reset
};

/// Encoder-velocity filter: a steady-state 2-state Kalman filter (angle, rate) per coordinate
/// (theta, beta of every leg) with a white-acceleration process model.
struct VelocityFilterConfig {
  double encoder_noise_rad = 0.0015;  ///< measurement noise std of theta and beta, rad
  double accel_noise_radps2 = 300.0;  ///< process noise: white angular acceleration, rad/s^2
};

/// Roll/pitch: complementary filter, gyro integrated, pulled toward the attitude measurement.
struct AttitudeFilterConfig {
  double time_constant_s = 0.05;  ///< 0: use the measured attitude directly
};

/// Contact-state thresholds, one set for every gait.
struct DetectorConfig {
  DetectorMode mode = DetectorMode::kFinal;
  double eps_tau_beta_nm = 1.5;    ///< paper eps_tau on |tau_hat_beta|, N m
  double eps_force_n = 15.0;       ///< paper eps_F on |F_hat_Rm|, N
  double min_drm_dtheta_m = 0.02;  ///< |dR_m/dtheta| below this: F_Rm undefined, the theta row
                                   ///< is scaled with this value instead, m/rad
  // Final detector (HMM on the score s = max(|tau_beta|/eps_tau, |F_Rm|/eps_F)).
  double score_slope = 3.6;    ///< log-likelihood ratio = slope * (s - s_ref)
  double exit_score = 1.39;    ///< s_ref while in stance (1 while in swing), in (0, 3]
  double p_touchdown = 0.038;  ///< P(swing -> stance) per sample
  double p_liftoff = 0.05;     ///< P(stance -> swing) per sample
  double p_enter = 0.9;        ///< enter stance when P(stance) > p_enter
  double p_exit = 0.3;         ///< leave stance when P(stance) < p_exit
  double min_stance_s = 0.0;   ///< minimum dwell in stance before lift-off, s
  double min_swing_s = 0.0;    ///< minimum dwell in swing before touchdown, s
  /// Final detector's own thresholds (score normalisation); 0 = eps_tau_beta_nm / eps_force_n.
  double final_eps_tau_beta_nm = 2.12;
  double final_eps_force_n = 10.0;
  /// Final detector: lag compensation w + lead_gain / lambda_det dw/dt of the detector
  /// channel's wrench (1 = inverts the observer's first-order low-pass), 0 = off.
  double lead_gain = 0.0;        ///< applied while the decided state is stance (lift-off)
  double lead_gain_swing = 0.0;  ///< applied while the decided state is swing (touchdown)
  /// Final detector: Euclidean norm of the normalised (tau_beta, F_Rm) instead of the max.
  bool score_euclidean = true;
  /// Final detector only: wheel-mode fallback for legs at the theta0 mechanical stop (the stop
  /// reacts the theta row and the rim's normal force passes through the hip, so tau_beta and
  /// F_Rm see almost no load). A leg whose estimated theta is within stop_theta_tol_rad of
  /// theta0 is held in stance when the body rows' vertical force (w_body F_z, 30 Hz channel)
  /// exceeds stop_weight_fraction * m_total g and its lowest tyre point (world-aligned frame
  /// from the estimated roll/pitch) is within stop_height_band_m of the lowest tyre point of
  /// all legs. stop_weight_fraction = 0 turns the fallback off.
  double stop_weight_fraction = 0.5;
  double stop_theta_tol_rad = DegToRad(1.0);
  double stop_height_band_m = 0.08;
  /// Wheel-mode fallback: a leg at the stop is in stance only while its share of the body
  /// wrench (least-squares split over the legs at the stop) exceeds this vertical force, N.
  double stop_min_force_n = 35.0;
  /// Wheel-mode fallback: a leg with theta above theta0 + this is held off the stop by its
  /// motors (not resting on it); there, where |dz_W/dtheta| of its lowest tyre point >=
  /// stop_theta_row_min_m (m/rad), the theta row sees the load and the torque detector decides.
  double stop_on_tol_rad = DegToRad(0.15);
  double stop_theta_row_min_m = 1.0;
  /// Weight of the theta rows of legs held off the stop in the fallback's split of the body
  /// wrench (StopLegVerticalForces), relative to the beta rows; 0 = left out.
  double stop_theta_row_weight = 30.0;
  /// Wheel-mode fallback, a leg off the stop (theta above theta0 + stop_on_tol_rad) needs its
  /// joint-row activity (JointRowActivity: |(tau_theta, tau_beta)|, each row averaged with its
  /// sign over the last stop_activity_window_s, s) to be at least stop_activity_min_nm (N m)
  /// to be held in stance by its share; 0 = no such condition.
  double stop_activity_min_nm = 0.1;
  double stop_activity_window_s = 0.025;
  /// Wheel-mode fallback at the lowest level: a positive share and the lowest tyre point
  /// within stop_low_band_m (m) of the lowest of all legs hold the leg in stance (off the stop:
  /// with activity >= stop_low_activity_min_nm, N m); stop_low_band_m = 0 turns this off.
  double stop_low_band_m = 0.002;
  double stop_low_activity_min_nm = 0.08;
  /// Final detector, a leg at the stop (theta <= theta0 + stop_theta_tol_rad) with the
  /// fallback on: the HMM's score reference while in swing (instead of 1) and while in stance
  /// (instead of exit_score); 0 = as off the stop (LegContactDetector::StanceReference).
  double stop_enter_score = 0.4;
  double stop_exit_score = 1.7;
};

/// Longest joint-row activity window of the wheel-mode fallback, samples
/// (detector.stop_activity_window_s / sample_period_s; fixed storage, no allocation).
inline constexpr int kMaxStopActivityWindowSamples = 128;
/// Longest window of the localisation's stillness prior, samples (its ring buffer).
inline constexpr int kMaxStillWindowSamples = 512;

/// Contact point localisation (paper eqs. 13-18).
struct LocalisationConfig {
  bool enabled = true;
  SearchMode search = SearchMode::kFast;
  double grid_step_rad = DegToRad(5.0);  ///< candidate spacing (paper: 5 deg)
  double upper_rim_max_rad =
      DegToRad(135.0);  ///< |alpha| limit on the upper rims (paper: 55 points)
  /// W = diag(1, 1, w_roll, w_pitch) of eq. 18, > 0 (the paper: one w > 1 on both rows).
  double roll_torque_weight = 0.3;
  double pitch_torque_weight = 9.0;
  double min_jacobian_cond = 1e-3;  ///< skip candidates with sigma_min/sigma_max(J_p) below
  /// Unilateral contact: skip candidates whose implied force F_p is not pushing into the leg
  /// within a friction cone of this coefficient about the surface normal (the ground can only
  /// push). 0 disables the test (the paper's unconstrained candidate set).
  double friction_cone_mu = 1.5;
  /// kappa of the added cost term kappa * F_t^2 per stance leg (F_t: candidate force along the
  /// surface), 1/N^2 scale as the wrench rows; 0 = the paper's cost.
  double tangential_force_weight = 0.01;
  /// Prior on the candidate's height above the leg's lowest grid point, N^2/m^2; 0 = off.
  /// Height along the estimated ground normal (ground_time_constant_s).
  double height_weight = 2.0e7;
  /// Heights above this cost the same as this (truncated quadratic), m.
  double height_cap_m = 0.005;
  /// Forgetting time of the ground plane fitted through the stance legs' tyre points
  /// (ground_plane.hpp), s; 0 = flat ground assumed (the normal is the world vertical). The
  /// normal sets "lowest" for the height prior, the search's seed and the payload estimate's
  /// tyre points.
  double ground_time_constant_s = 0.5;
  /// Prior on the jump from the previous sample's contact point of the leg, N^2/m^2; 0 = off.
  double continuity_weight = 1e6;
  /// Jumps longer than this cost the same as this (truncated quadratic), m.
  double continuity_cap_m = 0.02;
  /// Stillness prior (localisation.hpp): weight of the squared displacement of the
  /// candidate's material point over still_window_s, N^2/m^2; 0 = off.
  double still_weight = 5.0e7;
  /// Displacements longer than this cost the same as this (truncated quadratic), m.
  double still_cap_m = 0.005;
  /// Window of the displacement, s (both the leg and the legs it is referred to must have
  /// been in stance that long; at most kMaxStillWindowSamples - 1 samples).
  double still_window_s = 0.1;
  /// Each end of the window is the mean of the angles over this long (the angles' noise
  /// averaged out), s; still_window_s + still_average_s below kMaxStillWindowSamples samples.
  double still_average_s = 0.02;
  /// The term scales with the leg's contact force at the last sample below this, N (a
  /// lightly loaded contact slides), > 0.
  double still_force_n = 40.0;
  /// ... and by 1 / (1 + (d / this)^2), d = (R + r) turn^2 / 2 the second-order displacement
  /// of a rolling rim's contact point over the window (turn: |dtheta| + |dbeta| + |dpitch|), m.
  double still_rolling_tol_m = 0.0005;
  bool refine = true;         ///< continuous refinement of alpha after the grid search
  int refine_iterations = 3;  ///< Levenberg-Marquardt iterations (max)
  /// Stance legs at the theta0 stop (wheel mode): the stop carries the theta row, so the motor
  /// torques cannot place the contact. true: their point is the tyre point lowest in the
  /// world-aligned frame (flat ground assumed) and their forces the least-squares split of
  /// the body wrench left by the other legs, with their own beta rows. false: eqs. 13-18 as
  /// for every leg (the paper).
  bool stop_point_from_geometry = true;
};

/// Input sanity limits: a sample outside them is rejected (kEstimateBadInput, ValidateSample
/// of legwheel/sample_validation.hpp, the same check the transport applies). From
/// estimator.yaml: limits.max_abs_torque_nm, max_abs_gyro_radps, max_abs_accel_mps2,
/// max_stamp_gap_s; the other SampleLimits fields keep their defaults, and the theta range
/// comes from the robot description (Estimator::sample_limits).
struct InputLimits : SampleLimits {
  double max_stamp_gap_s = 0.05;  ///< a larger jump in stamp_s resets the observer
};

/// Everything the estimator reads from config/estimator.yaml.
struct EstimatorConfig {
  double sample_period_s = 0.001;  ///< nominal dt of the 1 kHz stream, s
  ObserverConfig observer;
  VelocityFilterConfig velocity;
  AttitudeFilterConfig attitude;
  DetectorConfig detector;
  LocalisationConfig localisation;
  InputLimits limits;
  AdaptationConfig adaptation;  ///< online noise and payload estimates (adaptation.hpp)
};

/// Loads and range-checks an estimator config (YAML, see config/estimator.yaml). Throws
/// ConfigError naming the file, key, value and range; unknown keys are rejected.
EstimatorConfig LoadEstimatorConfig(const std::string& path);
/// Same from YAML text; `source` names it in error messages.
EstimatorConfig LoadEstimatorConfigFromString(const std::string& yaml, const std::string& source);
/// Throws ConfigError if a programmatically built config is out of range.
void ValidateEstimatorConfig(const EstimatorConfig& config);

/// Every field of an EstimatorConfig with its key in config/estimator.yaml, range, unit and
/// meaning (see config_schema.hpp).
void VisitEstimatorConfig(ConfigVisitor& v, EstimatorConfig& c);

}  // namespace legwheel
