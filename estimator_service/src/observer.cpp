#include "legwheel/estimator/observer.hpp"

#include <cmath>
#include <complex>

namespace legwheel {

MomentumObserver::MomentumObserver(double lambda, double dt) {
  gamma_ = std::exp(-lambda * dt);
  beta_ = (1.0 - gamma_) / (gamma_ * dt);
}

const VecQ& MomentumObserver::Update(const VecQ& p, const VecQ& h) {
  if (!initialised_) {
    y_ = beta_ * p;  // tau_hat_0 = 0
    h_prev_ = h;
    initialised_ = true;
  } else {
    // h over the interval (k-1, k] by the trapezoidal rule: p_k - p_{k-1} is the integral of
    // h + tau_ext over that interval; the rectangle rule (h_k alone, as in the paper) leaves an
    // error of dt/2 * dh/dt, e.g. ~0.4 N on the base rows in a swinging gait.
    y_ = gamma_ * y_ + (1.0 - gamma_) * (beta_ * p + 0.5 * (h + h_prev_));
    h_prev_ = h;
  }
  tau_hat_ = beta_ * p - y_;
  return tau_hat_;
}

VelocityFilterGains MakeVelocityFilterGains(double sigma_z, double sigma_a, double dt) {
  // Discrete white-noise-acceleration model: x+ = F x + G a, G = [dt^2/2, dt], a ~ N(0, sa^2).
  const double R = sigma_z * sigma_z, q = sigma_a * sigma_a;
  double P00 = R, P01 = 0.0, P11 = q * 100.0;
  double k0 = 0.0, k1 = 0.0;
  for (int it = 0; it < 200000; ++it) {
    // Predict.
    const double g0 = 0.5 * dt * dt, g1 = dt;
    const double a00 = P00 + 2 * dt * P01 + dt * dt * P11 + q * g0 * g0;
    const double a01 = P01 + dt * P11 + q * g0 * g1;
    const double a11 = P11 + q * g1 * g1;
    // Update.
    const double S = a00 + R;
    const double nk0 = a00 / S, nk1 = a01 / S;
    P00 = (1 - nk0) * a00;
    P01 = (1 - nk0) * a01;
    P11 = a11 - nk1 * a01;
    if (std::abs(nk0 - k0) < 1e-14 && std::abs(nk1 - k1) < 1e-12 && it > 10) {
      k0 = nk0;
      k1 = nk1;
      break;
    }
    k0 = nk0;
    k1 = nk1;
  }
  VelocityFilterGains g;
  g.k_pos = k0;
  g.k_vel = k1;
  g.dt = dt;
  // Bandwidth of the rate estimate for a sinusoidal angle: find the frequency where
  // |H_rate(e^{jw}) / (j w)| drops to 1/sqrt(2).
  auto gain = [&](double f_hz) {
    const double w = 2.0 * M_PI * f_hz;
    const std::complex<double> z = std::exp(std::complex<double>(0.0, w * dt));
    // x_{k} = (I - K H) F x_{k-1} + K z_k ; rate transfer from measurement.
    const double f00 = 1 - k0, f01 = (1 - k0) * dt, f10 = -k1, f11 = 1 - k1 * dt;
    // (zI - A)^{-1} z K, take row 1.
    const std::complex<double> d = (z - f00) * (z - f11) - f01 * f10;
    const std::complex<double> r1 = ((z - f00) * k1 + f10 * k0) * z / d;
    return std::abs(r1) / w;
  };
  double lo = 0.1, hi = 0.5 / dt;
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    if (gain(mid) > std::sqrt(0.5))
      lo = mid;
    else
      hi = mid;
  }
  g.bandwidth_hz = lo;
  return g;
}

}  // namespace legwheel
