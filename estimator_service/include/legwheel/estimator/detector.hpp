// Contact-state detectors of one leg, fed with the leg's estimated external wrench.
//
// F_Rm = tau_theta / (dR_m/dtheta) with |dR_m/dtheta| floored at min_drm_dtheta_m (near wheel
// mode R_m is not a coordinate; there the theta row is scaled by the floor instead).
//  - Paper (eq. 12): s = max(|tau_beta| / eps_tau, |F_Rm| / eps_F) on the paper's observer
//    channel (observer.cutoff_hz, 30 Hz); stance iff s > 1. Probability output 1 or 0.
//  - Final: the same wrench from a faster observer channel (observer.detector_cutoff_hz,
//    55 Hz: less lag at touchdown/lift-off), normalised by its own thresholds and combined
//    with the Euclidean norm (FinalScore):
//      s = sqrt((tau_beta / final_eps_tau)^2 + (F_Rm / final_eps_F)^2)
//    (a Mahalanobis-like score against a diagonal swing-noise scale: a moderate load seen on
//    both rows counts, where the max norm needs one row alone above its threshold), optional
//    lag compensation w + lead_gain / lambda dw/dt (measured: no gain, shipped off), then a
//    two-state hidden Markov model, forward (Bayes) filter per sample:
//      prior  P- = P (1 - p_liftoff) + (1 - P) p_touchdown
//      LLR    l  = score_slope (s - s_ref), clamped to [-30, 30]; s_ref = 1 while the decided
//                  state is swing, exit_score while it is stance
//      P      = P- e^l / (P- e^l + 1 - P-)
//    The stance probability is P. The binary state has hysteresis (enter when P > p_enter,
//    leave when P < p_exit) and minimum dwell times in each state. exit_score > 1 (shipped
//    1.4) ends a stance while the lagging filtered wrench of an unloading leg is still well
//    above the swing noise: lift-off delay 4 -> 2 ms. The small transition probabilities
//    (0.05) give the filter memory: a 1-2 sample dip in stance or spike in swing is held.
//    Measured figures (seed 1 and 2, all gaits): estimator_service/README.md.
//  - Final, wheel-mode fallback (stop_weight_fraction > 0; applied in Estimator::Step, not in
//    this class, because it needs the body wrench and the kinematics of all legs): at the
//    theta0 mechanical stop the stop reacts the theta row of the ground force and the rim's
//    normal force passes through the hip, so tau_beta and F_Rm carry almost no contact
//    signature. A leg whose estimated theta is <= theta0 + stop_theta_tol_rad is output as
//    stance (probability 1) when the body rows' vertical force w_body F_z (30 Hz channel)
//    exceeds stop_weight_fraction * m_total g and its lowest tyre point (ProjectOntoRim of a
//    far point straight below the hip, world-aligned frame from the estimated roll/pitch) is
//    within stop_height_band_m of the lowest tyre point of all legs, and its share of the body
//    wrench exceeds stop_min_force_n (stop_fallback.hpp; a leg held just off the stop by its
//    motors is left to the HMM where its theta row sees the load). The HMM keeps running
//    underneath, at the stop with its own references (stop_enter_score, stop_exit_score:
//    StanceReference); the paper detector is never changed. No leg near the stop: no effect.
// No ground truth and no gait timing is used; one config for every gait.
#pragma once

#include <algorithm>
#include <cmath>

#include "legwheel/estimator/estimator.hpp"

namespace legwheel {

/// F_Rm used by the detectors (see above). Sets *valid when |dR_m/dtheta| >= the floor.
inline double DetectorForce(double tau_theta, double drm_dtheta, double floor_m, bool* valid) {
  *valid = std::abs(drm_dtheta) >= floor_m;
  const double d = *valid ? drm_dtheta : (drm_dtheta >= 0.0 ? floor_m : -floor_m);
  return tau_theta / d;
}

/// Normalised score of the paper's thresholds.
inline double DetectorScore(const DetectorConfig& c, double tau_beta, double force) {
  return std::max(std::abs(tau_beta) / c.eps_tau_beta_nm, std::abs(force) / c.eps_force_n);
}

class LegContactDetector {
 public:
  LegContactDetector() = default;
  /// lambda_det_radps: cut-off of the observer channel feeding the final detector (for the
  /// lag compensation), rad/s.
  LegContactDetector(const DetectorConfig& config, double dt, double lambda_det_radps = 0.0)
      : c_(config), dt_(dt), lambda_(lambda_det_radps) {
    eps_tau_ = c_.final_eps_tau_beta_nm > 0.0 ? c_.final_eps_tau_beta_nm : c_.eps_tau_beta_nm;
    eps_f_ = c_.final_eps_force_n > 0.0 ? c_.final_eps_force_n : c_.eps_force_n;
    lead_ = lambda_ > 0.0 ? c_.lead_gain / (lambda_ * dt_) : 0.0;
    lead_swing_ = lambda_ > 0.0 ? c_.lead_gain_swing / (lambda_ * dt_) : 0.0;
  }
  void Reset() {
    p_ = 0.5;
    stance_ = false;
    dwell_s_ = 0.0;
    have_prev_ = false;
    prev_tau_ = prev_f_ = 0.0;
    s_final_ = 0.0;
  }
  /// Final-detector score of the detector-channel wrench (tau_beta, F_Rm): lag-compensated
  /// (w + lead_gain / lambda dw/dt, the inverse of the observer's first-order response for
  /// lead_gain = 1), normalised by the final thresholds, max or Euclidean norm.
  double FinalScore(double tau_beta, double force) {
    // The lead applied depends on the decided state: lead_gain in stance (early lift-off: the
    // wrench of an unloading leg falls steadily, large against the noise), lead_gain_swing in
    // swing (the derivative of the swing noise would raise false touchdowns).
    const double lead = stance_ ? lead_ : lead_swing_;
    double tb = tau_beta, f = force;
    if (have_prev_ && lead > 0.0) {
      tb += lead * (tau_beta - prev_tau_);
      f += lead * (force - prev_f_);
    }
    prev_tau_ = tau_beta;
    prev_f_ = force;
    have_prev_ = true;
    const double a = std::abs(tb) / eps_tau_, b = std::abs(f) / eps_f_;
    s_final_ = c_.score_euclidean ? std::sqrt(a * a + b * b) : std::max(a, b);
    return s_final_;
  }
  /// One sample: s_paper (score of the paper's channel and thresholds) decides the paper mode,
  /// s (FinalScore) drives the HMM; at_stop: the leg is at the theta0 stop (wheel mode), where
  /// the HMM's references are stop_enter_score / stop_exit_score (see StanceReference).
  /// Returns the state of `mode`, writes P(stance).
  bool Update(double s_paper, double s, DetectorMode mode, bool at_stop, double* probability) {
    // HMM forward step (run in both modes so that switching mode is seamless).
    const double prior = p_ * (1.0 - c_.p_liftoff) + (1.0 - p_) * c_.p_touchdown;
    // Hysteresis in the emission: evidence is measured against 1 in swing and against
    // exit_score in stance. Shipped 1.4 (> 1): an unloading leg, whose lagging filtered wrench
    // is still above the swing noise, leaves stance early; a value < 1 would hold it longer.
    double l = c_.score_slope * (s - StanceReference(at_stop));
    l = std::min(30.0, std::max(-30.0, l));
    const double el = std::exp(l);
    p_ = prior * el / (prior * el + 1.0 - prior);
    dwell_s_ += dt_;
    if (stance_) {
      if (p_ < c_.p_exit && dwell_s_ >= c_.min_stance_s) {
        stance_ = false;
        dwell_s_ = 0.0;
      }
    } else {
      if (p_ > c_.p_enter && dwell_s_ >= c_.min_swing_s) {
        stance_ = true;
        dwell_s_ = 0.0;
      }
    }
    if (mode == DetectorMode::kPaper) {
      const bool st = s_paper > 1.0;
      *probability = st ? 1.0 : 0.0;
      return st;
    }
    *probability = p_;
    return stance_;
  }
  /// Same score for both modes, off the stop (unit tests, single-channel use).
  bool Update(double s, DetectorMode mode, double* probability) {
    return Update(s, s, mode, false, probability);
  }
  /// The HMM's emission reference s_ref for the next sample: while the decided state is
  /// stance exit_score, else 1; for a leg at the theta0 stop with the wheel-mode fallback on
  /// (stop_weight_fraction > 0) stop_exit_score / stop_enter_score instead (0: as off the
  /// stop). There the stop and the motors' torque against it take part of the theta row: a
  /// loaded wheel scores less than the same load off the stop, and a wheel that has just left
  /// the ground keeps the motors' torque against the stop in its theta row for 20-40 ms
  /// (wheel_obstacles), a score above exit_score with no load.
  double StanceReference(bool at_stop) const {
    const bool stop = at_stop && c_.stop_weight_fraction > 0.0;
    if (stance_) return stop && c_.stop_exit_score > 0.0 ? c_.stop_exit_score : c_.exit_score;
    return stop && c_.stop_enter_score > 0.0 ? c_.stop_enter_score : 1.0;
  }
  double probability() const { return p_; }

 private:
  DetectorConfig c_;
  double dt_ = 0.001;
  double lambda_ = 0.0;
  double eps_tau_ = 1.0, eps_f_ = 10.0, lead_ = 0.0, lead_swing_ = 0.0;
  double p_ = 0.5;
  bool stance_ = false;
  double dwell_s_ = 0.0;
  bool have_prev_ = false;
  double prev_tau_ = 0.0, prev_f_ = 0.0, s_final_ = 0.0;
};

}  // namespace legwheel
