// Contact-state detectors of one leg, fed with the leg's estimated external wrench.
//
// Both use the paper's normalised score s = max(|tau_beta| / eps_tau, |F_Rm| / eps_F), where
// F_Rm = tau_theta / (dR_m/dtheta) with |dR_m/dtheta| floored at min_drm_dtheta_m (near wheel
// mode R_m is not a coordinate; there the theta row is scaled by the floor instead).
//  - Paper (eq. 12): stance iff s > 1. Probability output 1 or 0.
//  - Final: a two-state hidden Markov model, forward (Bayes) filter per sample:
//      prior  P- = P (1 - p_liftoff) + (1 - P) p_touchdown
//      LLR    l  = score_slope (s - s_ref), clamped to [-30, 30]; s_ref = 1 while the decided
//                  state is swing, exit_score (< 1) while it is stance (score hysteresis)
//      P      = P- e^l / (P- e^l + 1 - P-)
//    The stance probability is P. The binary state has hysteresis (enter when P > p_enter,
//    leave when P < p_exit) and minimum dwell times in each state.
#pragma once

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
  LegContactDetector(const DetectorConfig& config, double dt) : c_(config), dt_(dt) {}
  void Reset() {
    p_ = 0.5;
    stance_ = false;
    dwell_s_ = 0.0;
  }
  /// One sample with score s; returns the state of `mode`, writes P(stance).
  bool Update(double s, DetectorMode mode, double* probability) {
    // HMM forward step (run in both modes so that switching mode is seamless).
    const double prior = p_ * (1.0 - c_.p_liftoff) + (1.0 - p_) * c_.p_touchdown;
    // Hysteresis in the emission: evidence is measured against 1 in swing, against
    // exit_score (< 1) in stance, so a leg unloading at the end of stance stays in stance.
    double l = c_.score_slope * (s - (stance_ ? c_.exit_score : 1.0));
    l = std::min(30.0, std::max(-30.0, l));
    const double el = std::exp(l);
    p_ = prior * el / (prior * el + 1.0 - prior);
    dwell_s_ += dt_;
    if (stance_) {
      if (p_ < c_.p_exit && dwell_s_ >= c_.min_stance_s) { stance_ = false; dwell_s_ = 0.0; }
    } else {
      if (p_ > c_.p_enter && dwell_s_ >= c_.min_swing_s) { stance_ = true; dwell_s_ = 0.0; }
    }
    if (mode == DetectorMode::kPaper) {
      const bool st = s > 1.0;
      *probability = st ? 1.0 : 0.0;
      return st;
    }
    *probability = p_;
    return stance_;
  }
  double probability() const { return p_; }

 private:
  DetectorConfig c_;
  double dt_ = 0.001;
  double p_ = 0.5;
  bool stance_ = false;
  double dwell_s_ = 0.0;
};

}  // namespace legwheel
