// Public API of the contact estimator: simplified 12-DOF dynamics, discrete generalized
// momentum observer, contact state detector, contact point localisation.
// This is the only header the service (DDS), the offline replay, the tests and the benchmarks
// need. Plain C++17, no DDS, no Bullet.
//
// Real-time contract: the constructor and LoadEstimatorConfig allocate and may throw
// (ConfigError, std::invalid_argument). Step() and Reset() never allocate, never throw and
// never log; faults come back as EstimateStatus bits (common/include/legwheel/types.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "legwheel/estimator/adaptation.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sample_validation.hpp"
#include "legwheel/types.hpp"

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
  double detector_cutoff_hz = 0.0;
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
  double eps_tau_beta_nm = 1.0;    ///< paper eps_tau on |tau_hat_beta|, N m
  double eps_force_n = 10.0;       ///< paper eps_F on |F_hat_Rm|, N
  double min_drm_dtheta_m = 0.02;  ///< |dR_m/dtheta| below this: F_Rm undefined, the theta row
                                   ///< is scaled with this value instead, m/rad
  // Final detector (HMM on the score s = max(|tau_beta|/eps_tau, |F_Rm|/eps_F)).
  double score_slope = 3.0;    ///< log-likelihood ratio = slope * (s - s_ref)
  double exit_score = 0.5;     ///< s_ref while in stance (1 while in swing), in (0, 3]
  double p_touchdown = 0.02;   ///< P(swing -> stance) per sample
  double p_liftoff = 0.02;     ///< P(stance -> swing) per sample
  double p_enter = 0.6;        ///< enter stance when P(stance) > p_enter
  double p_exit = 0.4;         ///< leave stance when P(stance) < p_exit
  double min_stance_s = 0.02;  ///< minimum dwell in stance before lift-off, s
  double min_swing_s = 0.02;   ///< minimum dwell in swing before touchdown, s
  /// Final detector's own thresholds (score normalisation); 0 = eps_tau_beta_nm / eps_force_n.
  double final_eps_tau_beta_nm = 0.0;
  double final_eps_force_n = 0.0;
  /// Final detector: lag compensation w + lead_gain / lambda_det dw/dt of the detector
  /// channel's wrench (1 = inverts the observer's first-order low-pass), 0 = off.
  double lead_gain = 0.0;        ///< applied while the decided state is stance (lift-off)
  double lead_gain_swing = 0.0;  ///< applied while the decided state is swing (touchdown)
  /// Final detector: Euclidean norm of the normalised (tau_beta, F_Rm) instead of the max.
  bool score_euclidean = false;
  /// Final detector only: wheel-mode fallback for legs at the theta0 mechanical stop (the stop
  /// reacts the theta row and the rim's normal force passes through the hip, so tau_beta and
  /// F_Rm see almost no load). A leg whose estimated theta is within stop_theta_tol_deg of
  /// theta0 is held in stance when the body rows' vertical force (w_body F_z, 30 Hz channel)
  /// exceeds stop_weight_fraction * m_total g and its lowest tyre point (world-aligned frame
  /// from the estimated roll/pitch) is within stop_height_band_m of the lowest tyre point of
  /// all legs. stop_weight_fraction = 0 turns the fallback off.
  double stop_weight_fraction = 0.0;
  double stop_theta_tol_deg = 1.0;
  double stop_height_band_m = 0.025;
};

/// Contact point localisation (paper eqs. 13-18).
struct LocalisationConfig {
  bool enabled = true;
  SearchMode search = SearchMode::kFast;
  double grid_step_deg = 5.0;        ///< candidate spacing (paper: 5 deg)
  double upper_rim_max_deg = 135.0;  ///< |alpha| limit on the upper rims (paper: 55 points)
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
  double height_weight = 5000.0;
  /// Prior on the jump from the previous sample's contact point of the leg, N^2/m^2; 0 = off.
  double continuity_weight = 0.0;
  /// Jumps longer than this cost the same as this (truncated quadratic), m.
  double continuity_cap_m = 0.02;
  bool refine = true;         ///< continuous refinement of alpha after the grid search
  int refine_iterations = 8;  ///< Levenberg-Marquardt iterations (max)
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

/// The estimator. One instance per robot; not thread-safe (call Step from one thread).
class Estimator {
 public:
  /// Needs a valid robot description (LoadRobotDescription) and config; fits R_m, I_c,
  /// allocates all scratch. Throws ConfigError on an invalid config.
  Estimator(const RobotDescription& robot, const EstimatorConfig& config);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;

  /// Processes one 1 kHz sensor sample and fills *out (seq, stamp, robot_id copied; per-leg
  /// state, probability, wrench, contact point and force; w_body; residual; compute time).
  /// Returns the EstimateStatus bits also written to out->status. Never allocates or throws.
  /// A sample with NaN/inf/out-of-range fields is not used: the internal state is kept, the
  /// output holds the last good estimate with kEstimateBadInput set.
  uint32_t Step(const SensorSample& sample, ContactEstimate* out);

  /// Re-initialises the filters and the observer; the next Step starts a new warm-up.
  void Reset();

  /// The config in use.
  const EstimatorConfig& config() const;
  /// The limits Step validates every sample against: config().limits with the robot's theta
  /// range (joint limits widened by 5 deg). Give the same to the transport so that both
  /// reject the same samples.
  const SampleLimits& sample_limits() const;

  /// Current noise and payload estimates (all neutral when adaptation is off or the detector
  /// mode is paper).
  AdaptationState adaptation_state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel
