// Online noise and payload estimates (adaptation.hpp).
#include "legwheel/estimator/adaptation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace legwheel {

EncoderNoiseEstimator::EncoderNoiseEstimator(double nominal_sigma_rad, double time_constant_s,
                                             double dt_s)
    : nominal_(nominal_sigma_rad), alpha_(1.0 - std::exp(-dt_s / time_constant_s)) {
  Reset();
}

void EncoderNoiseEstimator::Reset() {
  var_d3_ = 20.0 * nominal_ * nominal_;
  count_ = 0;
}

void EncoderNoiseEstimator::Update(const std::array<double, kNumMotors>& z) {
  if (count_ >= 3) {
    // Third difference z_k - 3 z_{k-1} + 3 z_{k-2} - z_{k-3}: variance 20 sigma^2.
    double sum = 0.0;
    const double clip = 16.0 * var_d3_;
    for (int m = 0; m < kNumMotors; ++m) {
      const double d3 = z[m] - 3.0 * hist_[0][m] + 3.0 * hist_[1][m] - hist_[2][m];
      sum += std::min(d3 * d3, clip);
    }
    var_d3_ += alpha_ * (sum / kNumMotors - var_d3_);
  } else {
    ++count_;
  }
  hist_[2] = hist_[1];
  hist_[1] = hist_[0];
  hist_[0] = z;
}

double EncoderNoiseEstimator::sigma_rad() const { return std::sqrt(var_d3_ / 20.0); }
double EncoderNoiseEstimator::scale() const { return sigma_rad() / nominal_; }

VelocityGainSchedule::VelocityGainSchedule(double nominal_sigma_rad, double accel_noise_radps2,
                                           double dt_s, double max_scale)
    : max_scale_(max_scale) {
  for (int i = 0; i < kPoints; ++i) {
    const double s = 1.0 + (max_scale_ - 1.0) * i / (kPoints - 1);
    table_[i] = MakeVelocityFilterGains(s * nominal_sigma_rad, accel_noise_radps2, dt_s);
  }
  current_ = table_[0];
}

const VelocityFilterGains& VelocityGainSchedule::At(double s) {
  if (max_scale_ <= 1.0 || s <= 1.0) return table_[0];
  const double x = std::min(1.0, (s - 1.0) / (max_scale_ - 1.0)) * (kPoints - 1);
  const int i = std::min(kPoints - 2, static_cast<int>(x));
  const double w = x - i;
  current_ = table_[i];
  current_.k_pos = (1.0 - w) * table_[i].k_pos + w * table_[i + 1].k_pos;
  current_.k_vel = (1.0 - w) * table_[i].k_vel + w * table_[i + 1].k_vel;
  return current_;
}

PayloadEstimator::PayloadEstimator(const AdaptationConfig& config, double model_mass_kg,
                                   double dt_s)
    : c_(config),
      model_mass_(model_mass_kg),
      alpha_(1.0 - std::exp(-dt_s / config.mass_time_constant_s)),
      dt_(dt_s) {
  Reset();
}

void PayloadEstimator::Reset() {
  mean_f_ = mean_a_ = 0.0;
  stance_time_ = 0.0;
  applied_ = 0.0;
}

void PayloadEstimator::Update(double sum_fz_W, double fz_W, bool any_stance) {
  if (!any_stance) return;  // a flight phase carries no ground force to balance
  // The balance holds on average over whole strides: both means over the same samples, a
  // plain running mean until it spans the time constant, then exponential.
  stance_time_ += dt_;
  const double a = std::max(alpha_, dt_ / stance_time_);
  mean_f_ += a * (sum_fz_W - mean_f_);
  mean_a_ += a * (fz_W - mean_a_);
  if (stance_time_ < c_.mass_min_time_s) return;
  const double d = raw_delta_mass_kg();
  const double mag = std::max(0.0, std::abs(d) - c_.mass_dead_band_kg);
  applied_ = std::copysign(std::min(mag, c_.mass_max_kg), d);
}

double PayloadEstimator::raw_delta_mass_kg() const {
  return mean_a_ > 1.0 ? mean_f_ / mean_a_ - model_mass_ : 0.0;
}

namespace {

// World-vertical component of a ground force given in the hip frame's (x, z) axes, N, at the
// body attitude (rad).
double VerticalOfHipForceW(const Vec2& f_H, double roll, double pitch) {
  return -std::sin(pitch) * f_H.x() + std::cos(pitch) * std::cos(roll) * f_H.y();
}

}  // namespace

double VerticalGroundForceW(const Mat2& J_eta, double tau_theta, double tau_beta, double roll,
                            double pitch) {
  const double det = J_eta.determinant();
  if (std::abs(det) < 1e-6) return 0.0;
  const Vec2 f_H = J_eta.transpose().inverse() * Vec2(tau_theta, tau_beta);
  return VerticalOfHipForceW(f_H, roll, pitch);
}

double PayloadLegForceW(const RimPoint& lowest, double tau_theta, double tau_beta,
                        bool contact_valid, const Vec2& p_contact_H, const Vec2& f_contact_H,
                        double away_m, double roll, double pitch) {
  if (away_m > 0.0 && contact_valid && (p_contact_H - lowest.p_H).norm() > away_m)
    return VerticalOfHipForceW(f_contact_H, roll, pitch);
  return VerticalGroundForceW(lowest.J_eta, tau_theta, tau_beta, roll, pitch);
}

}  // namespace legwheel
