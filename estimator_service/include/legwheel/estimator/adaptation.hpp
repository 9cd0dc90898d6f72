// Online adaptation of the estimator to conditions it was not tuned on, from its own inputs
// only (no ground truth, nothing told about the condition):
//  - EncoderNoiseEstimator: the encoder noise level from the third differences of the raw
//    motor angles (white noise of std sigma gives a third difference of variance 20 sigma^2;
//    the motion's own contribution, jerk dt^3, is ~1e-4 rad at 1 kHz against 6.7e-3 rad of
//    noise). Above nominal, the velocity filter's gains and the final detector's thresholds are
//    scheduled on it (estimator.cpp).
//  - PayloadEstimator: the mass the body really carries, from the long-time balance of the
//    ground forces of the detected stance legs (each leg's force from its own two motor
//    torques at its lowest tyre point, so it does not depend on the body wrench it corrects)
//    against the vertical specific force: sum F_z,W = m (a_z + g) averages to m <f_z,W>.
//    The difference to the model mass enters the observer's translation rows (m f).
// Fixed size, no allocation after construction. Config: EstimatorConfig::adaptation.
#pragma once

#include <array>

#include "legwheel/estimator/observer.hpp"
#include "legwheel/linkage.hpp"
#include "legwheel/rim.hpp"
#include "legwheel/types.hpp"

namespace legwheel {

/// estimator.yaml `adaptation:`. Applies to the final detector's pipeline only: with
/// detector.mode paper the estimator runs unadapted (the paper's baseline).
struct AdaptationConfig {
  bool enabled = true;
  double noise_time_constant_s = 1.0;  ///< averaging of the encoder noise variance, s
  /// Noise scale k = sigma_hat / velocity.encoder_noise_rad is used as s = max(1, k / band):
  /// at nominal noise (k ~ 1 +- 0.02) nothing changes.
  double noise_dead_band = 1.1;
  double noise_max_scale = 4.0;  ///< s is clamped to [1, this]
  /// Final detector thresholds times s^threshold_exponent (the velocity filter already
  /// rejects part of the extra noise when it is rescheduled).
  double threshold_exponent = 0.08;
  bool schedule_velocity_filter = true;  ///< velocity filter gains for sigma_z = s * nominal
  double mass_time_constant_s = 3.0;     ///< averaging of the payload estimate, s
  double mass_min_time_s = 2.0;          ///< stance time before the estimate is used, s
  /// |m_hat - m_model| below this is treated as zero (and this much is taken off above it).
  double mass_dead_band_kg = 0.5;
  double mass_max_kg = 20.0;  ///< |payload| clamp, kg
  /// A leg whose last localised contact lies further than this from its tyre point lowest
  /// along the ground normal (a rim on a stair nosing) gives the payload balance its force
  /// at that contact, not at the lowest point, m; 0 = always the lowest point.
  double mass_force_away_m = 0.03;
  /// Roll/pitch inertia of the estimated payload dm, as a fraction of a payload spread like
  /// the body (dm / m_body I_body): 1 = like the body, 0 = a point mass at the COM.
  double payload_inertia_fraction = 0.0;
};

/// What the adaptation currently assumes (Estimator::adaptation_state, diagnostics).
struct AdaptationState {
  double encoder_sigma_rad = 0.0;  ///< estimated encoder noise std, rad
  double noise_scale = 1.0;        ///< s applied (1 = nominal)
  double payload_kg = 0.0;         ///< payload applied to the model, kg
  double payload_raw_kg = 0.0;     ///< raw payload estimate, kg
};

/// Encoder noise std from the third differences of the motor angles (pooled over all
/// motors, exponentially averaged, each sample's contribution clipped at 16x the current
/// variance so that impacts do not inflate it). Starts at the nominal value.
class EncoderNoiseEstimator {
 public:
  EncoderNoiseEstimator() = default;
  /// nominal_sigma_rad: the encoder noise std the config assumes (velocity.encoder_noise_rad);
  /// time_constant_s: averaging; dt_s: sample period.
  EncoderNoiseEstimator(double nominal_sigma_rad, double time_constant_s, double dt_s);
  void Reset();
  /// One sample of the raw motor angles (order of SensorSample::motor_angle_rad), rad.
  void Update(const std::array<double, kNumMotors>& motor_angle_rad);
  /// Estimated encoder noise std, rad.
  double sigma_rad() const;
  /// sigma_rad() / nominal.
  double scale() const;

 private:
  double nominal_ = 0.0015, alpha_ = 0.001, var_d3_ = 0.0;
  std::array<std::array<double, kNumMotors>, 3> hist_{};
  int count_ = 0;
};

/// Velocity filter gains for sigma_z = s * nominal over s in [1, max_scale], tabulated at
/// construction (MakeVelocityFilterGains), linearly interpolated in s (no allocation).
class VelocityGainSchedule {
 public:
  VelocityGainSchedule() = default;
  VelocityGainSchedule(double nominal_sigma_rad, double accel_noise_radps2, double dt_s,
                       double max_scale);
  /// Gains at noise scale s (clamped to the table's range).
  const VelocityFilterGains& At(double s);

 private:
  static constexpr int kPoints = 25;
  std::array<VelocityFilterGains, kPoints> table_{};
  double max_scale_ = 1.0;
  VelocityFilterGains current_;
};

/// Payload (mass carried by the body beyond the model's m_total), kg.
class PayloadEstimator {
 public:
  PayloadEstimator() = default;
  /// model_mass_kg: the estimator model's total mass; dt_s: sample period.
  PayloadEstimator(const AdaptationConfig& config, double model_mass_kg, double dt_s);
  void Reset();
  /// sum_fz_W: vertical ground force summed over the detected stance legs, N (world up);
  /// fz_W: vertical specific force of the body (accelerometer in the world frame), m/s^2;
  /// any_stance: at least one leg detected in stance.
  void Update(double sum_fz_W, double fz_W, bool any_stance);
  /// The payload applied to the model (dead band and clamp applied), kg; 0 until
  /// mass_min_time_s of stance.
  double delta_mass_kg() const { return applied_; }
  /// The raw estimate m_hat - m_model, kg (diagnostics).
  double raw_delta_mass_kg() const;

 private:
  AdaptationConfig c_;
  double model_mass_ = 1.0, alpha_ = 0.001, dt_ = 0.001;
  double mean_f_ = 0.0, mean_a_ = 0.0, stance_time_ = 0.0, applied_ = 0.0;
};

/// Vertical (world) component of the ground force on a leg whose contact is at the rim point
/// with Jacobian J_eta = dP/d(theta, beta) (hip frame x, z), from the leg's external
/// generalized forces (tau_theta, tau_beta): F_H = J_eta^-T tau. Attitude from roll/pitch, rad.
/// Returns 0 when J_eta is near singular.
double VerticalGroundForceW(const Mat2& J_eta, double tau_theta, double tau_beta, double roll,
                            double pitch);

/// The leg's vertical (world) ground force for the payload balance. Needs its tyre point
/// lowest along the ground normal (`lowest`: p_H and J_eta, hip frame), its external
/// generalized forces (tau_theta, tau_beta, N m), its last localised contact (`contact_valid`,
/// `p_contact_H`, m, and the contact force `f_contact_H`, hip axes, N), away_m (m; 0 = off)
/// and the attitude (rad). Returns the force at the localised contact when that lies further
/// than away_m from the lowest point (a rim on a stair nosing: the lowest point's force reads
/// the load wrong), else VerticalGroundForceW at the lowest point (which does not depend on
/// the localiser, whose points depend on the payload), N.
double PayloadLegForceW(const RimPoint& lowest, double tau_theta, double tau_beta,
                        bool contact_valid, const Vec2& p_contact_H, const Vec2& f_contact_H,
                        double away_m, double roll, double pitch);

}  // namespace legwheel
