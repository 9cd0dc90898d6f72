#include "still_window.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace legwheel {

StillWindow::StillWindow(const LocalisationConfig& config, double sample_period_s,
                         const std::array<Eigen::Vector3d, kNumLegs>& p_BoH_B,
                         double rim_plus_tyre_m)
    : on_(config.still_weight > 0.0),
      period_s_(sample_period_s),
      window_(static_cast<int>(std::lround(config.still_window_s / sample_period_s))),
      average_(
          std::max(1, static_cast<int>(std::lround(config.still_average_s / sample_period_s)))),
      force_n_(config.still_force_n),
      rolling_tol_m_(config.still_rolling_tol_m),
      rim_plus_tyre_m_(rim_plus_tyre_m),
      p_BoH_B_(p_BoH_B) {
  Reset();
}

void StillWindow::Reset() {
  count_ = 0;
  head_ = 0;
  for (auto& w : ring_) w = Sample{};
  phi_B_.setZero();
  stance_age_.fill(0);
  contact_ok_.fill(false);
}

void StillWindow::Update(const VecQ& q, const std::array<double, 3>& gyro_B,
                         const std::array<bool, kNumLegs>& stance) {
  if (!on_) return;
  phi_B_ += period_s_ * Eigen::Vector3d(gyro_B[0], gyro_B[1], gyro_B[2]);
  const Sample& prev = ring_[head_];
  head_ = (head_ + 1) % kMaxStillWindowSamples;
  Sample& w = ring_[head_];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    w.theta[leg] = prev.theta[leg] + q[ThetaIndex(leg)];
    w.beta[leg] = prev.beta[leg] + q[BetaIndex(leg)];
    stance_age_[leg] = stance[leg] ? stance_age_[leg] + 1 : 0;
    if (!stance[leg]) contact_ok_[leg] = false;
  }
  w.phi_B = prev.phi_B + phi_B_;
  count_ = std::min(count_ + 1, kMaxStillWindowSamples);
}

void StillWindow::Input(int leg, double noise_s, StanceLegInput* in) const {
  if (!on_) return;
  const long avail = std::min<long>(stance_age_[leg], count_) - average_ - 1;
  if (avail < window_) return;
  // Means over the last average_ samples now and `lag` samples earlier, from the running
  // sums (averaging the angles' noise out).
  const double inv_m = 1.0 / average_;
  const Sample& a0 = At(0);
  const Sample& a1 = At(average_);
  const int lag = window_;
  const Sample* b0 = &At(lag);
  const Sample* b1 = &At(lag + average_);
  const Eigen::Vector3d dphi = inv_m * (a0.phi_B - a1.phi_B - b0->phi_B + b1->phi_B);
  // Leg j's change of (theta, beta) between the two means, rad.
  auto angle_change = [&](int j) -> Eigen::Vector2d {
    return inv_m * Eigen::Vector2d(a0.theta[j] - a1.theta[j] - b0->theta[j] + b1->theta[j],
                                   a0.beta[j] - a1.beta[j] - b0->beta[j] + b1->beta[j]);
  };
  const Eigen::Vector2d dq_leg = angle_change(leg);
  std::array<Eigen::Vector2d, kNumLegs> d_ref;  // body origin's displacement, (x, z) in {B}
  int num_ref = 0;
  for (int j = 0; j < kNumLegs; ++j) {
    if (j == leg || !contact_ok_[j] || stance_age_[j] <= lag + average_) continue;
    const Eigen::Vector2d dq = angle_change(j);
    const Eigen::Vector3d r =
        p_BoH_B_[j] + Eigen::Vector3d(contact_p_H_[j].x(), 0.0, contact_p_H_[j].y());
    const Eigen::Vector3d rot = dphi.cross(r);
    const Eigen::Vector2d joint = contact_J_[j] * dq;
    d_ref[num_ref++] = -Eigen::Vector2d(joint.x() + rot.x(), joint.y() + rot.z());
  }
  if (num_ref == 0) return;
  // Per component the median of the other legs' (the mean of two): one leg on a wrong
  // candidate does not move the reference.
  Eigen::Vector2d d_body;
  for (int c = 0; c < 2; ++c) {
    std::array<double, kNumLegs> v{};
    for (int r = 0; r < num_ref; ++r) v[r] = d_ref[r][c];
    std::sort(v.begin(), v.begin() + num_ref);
    d_body[c] = num_ref % 2 == 1 ? v[num_ref / 2] : 0.5 * (v[num_ref / 2 - 1] + v[num_ref / 2]);
  }
  const Eigen::Vector3d rot_h = dphi.cross(p_BoH_B_[leg]);
  in->d_hip_B = d_body + Eigen::Vector2d(rot_h.x(), rot_h.z());
  in->dtheta_rad = dq_leg.x();
  in->dbeta_rad = dq_leg.y();
  in->dpitch_rad = dphi.y();
  const double load = std::min(1.0, contact_f_[leg] / force_n_);
  // A rim rolling fast: the material point in contact now was not in contact over the whole
  // window; in pure rolling it moved by about (R + r) turn^2 / 2 (second order), so the term
  // fades where that reaches still_rolling_tol_m.
  const double turn = std::abs(dq_leg.x()) + std::abs(dq_leg.y()) + std::abs(dphi.y());
  const double rolled = 0.5 * rim_plus_tyre_m_ * turn * turn / rolling_tol_m_;
  in->still_gain = contact_ok_[leg] ? load / ((1.0 + rolled * rolled) * noise_s * noise_s) : 0.0;
}

void StillWindow::Remember(int leg, const LegContactPoint& cp) {
  contact_ok_[leg] = true;
  contact_p_H_[leg] = cp.p_HoC_H;
  contact_J_[leg] = cp.J_eta;
  contact_f_[leg] = cp.f_contact_H.norm();
}

}  // namespace legwheel
