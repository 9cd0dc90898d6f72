// Discrete-time generalized momentum observer (Bledt et al.; paper eq. 11 with the sign fixed):
//   y_k = gamma y_{k-1} + (1 - gamma) (beta_o p_k + h_k),  tau_hat_k = beta_o p_k - y_k
//   gamma = exp(-lambda dt), beta_o = (1 - gamma) / (gamma dt).
// tau_hat is the generalized external force through a first-order low-pass of cut-off lambda,
// for any momentum-like p with dp/dt = h + tau_ext. One change to the printed form: h_k is
// replaced by (h_k + h_{k-1}) / 2 (trapezoidal rule, see Update). Fixed size, no allocation.
#pragma once

#include "legwheel/estimator/dynamics.hpp"

namespace legwheel {

class MomentumObserver {
 public:
  /// lambda_radps > 0 (cut-off, rad/s), dt_s > 0 (sample period, s).
  MomentumObserver(double lambda_radps, double dt_s);
  /// Next output for momentum p_k (12) and known rate h_k (12). The first call after
  /// construction or Reset() initialises y so that tau_hat starts at zero.
  const VecQ& Update(const VecQ& p, const VecQ& h);
  void Reset() {
    initialised_ = false;
    tau_hat_.setZero();
  }
  const VecQ& tau_hat() const { return tau_hat_; }
  double gamma() const { return gamma_; }
  double beta() const { return beta_; }

 private:
  double gamma_ = 0.0, beta_ = 0.0;
  bool initialised_ = false;
  VecQ y_ = VecQ::Zero();
  VecQ h_prev_ = VecQ::Zero();
  VecQ tau_hat_ = VecQ::Zero();
};

/// Steady-state Kalman filter of a constant-velocity (white-acceleration) model for one angle:
/// state (angle, rate), measurement = angle. The gains are the converged Riccati solution for
/// measurement noise sigma_z and acceleration noise density sigma_a; one gain pair is shared
/// by all coordinates with the same noise. Its rate output lags a ramp by nothing and an
/// acceleration a by about a * (2 / omega_n^2) where omega_n ~ sqrt(sigma_a / sigma_z * ...);
/// see VelocityFilterGains::bandwidth_hz.
struct VelocityFilterGains {
  double k_pos = 0.0;  ///< position gain
  double k_vel = 0.0;  ///< velocity gain, 1/s
  double dt = 0.001;
  double bandwidth_hz = 0.0;  ///< -3 dB bandwidth of the rate estimate (computed numerically)
};
/// Gains for measurement noise std sigma_z (rad), white acceleration std sigma_a (rad/s^2 per
/// sample, i.e. a discrete acceleration noise), period dt (s).
VelocityFilterGains MakeVelocityFilterGains(double sigma_z, double sigma_a, double dt);

struct AngleRateFilter {
  double angle = 0.0;
  double rate = 0.0;
  bool initialised = false;
  /// One predict + update with measurement z (rad).
  void Update(const VelocityFilterGains& g, double z) {
    if (!initialised) {
      angle = z;
      rate = 0.0;
      initialised = true;
      return;
    }
    const double pred = angle + g.dt * rate;
    const double innov = z - pred;
    angle = pred + g.k_pos * innov;
    rate = rate + g.k_vel * innov;
  }
};

}  // namespace legwheel
