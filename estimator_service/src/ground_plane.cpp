// Ground plane from the legs' kinematics (ground_plane.hpp).
#include "ground_plane.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace legwheel {

GroundPlaneEstimator::GroundPlaneEstimator(double time_constant_s, double dt_s,
                                           double max_slope_rad)
    : alpha_(time_constant_s > 0.0 ? 1.0 - std::exp(-dt_s / time_constant_s) : 0.0),
      max_tan_(std::tan(max_slope_rad)),
      enabled_(time_constant_s > 0.0) {
  Reset();
}

void GroundPlaneEstimator::Reset() {
  A_.setZero();
  b_.setZero();
  n_W_ = Eigen::Vector3d::UnitZ();
}

void GroundPlaneEstimator::Update(const std::array<Eigen::Vector3d, kNumLegs>& p_W,
                                  const std::array<bool, kNumLegs>& use) {
  if (!enabled_) return;
  // Rows relative to the mean of the legs in use: the plane's height z0 drops out, only the
  // slopes (g_x, g_y) are fitted.
  int n = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < kNumLegs; ++k) {
    if (!use[k]) continue;
    mean += p_W[k];
    ++n;
  }
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  if (n >= 2) {
    mean /= n;
    for (int k = 0; k < kNumLegs; ++k) {
      if (!use[k]) continue;
      const Eigen::Vector3d d = p_W[k] - mean;
      const Eigen::Vector2d dxy(d.x(), d.y());
      A.noalias() += dxy * dxy.transpose();
      b += dxy * d.z();
    }
  }
  A_ += alpha_ * (A - A_);
  b_ += alpha_ * (b - b_);
  // A small ridge (1e-4 m^2, against ~0.2 m^2 for four legs) keeps the slope at 0 along a
  // direction no stance pattern has spanned yet.
  const Eigen::Matrix2d Ar = A_ + 1e-4 * Eigen::Matrix2d::Identity();
  Eigen::Vector2d g = Ar.inverse() * b_;
  g.x() = std::clamp(g.x(), -max_tan_, max_tan_);
  g.y() = std::clamp(g.y(), -max_tan_, max_tan_);
  n_W_ = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

TyrePoint TyrePointAlongNormal(const LinkageGeometry& linkage, const Eigen::Vector3d& p_BoH_B,
                               double theta, double beta, const Eigen::Vector3d& n_B) {
  // The leg moves in the hip frame's (x, z) plane: the downward direction projected on it.
  Vec2 down(-n_B.x(), -n_B.z());
  const double len = down.norm();
  down = len > 1e-9 ? Vec2(down / len) : Vec2(0.0, -1.0);
  const RimGeometry geom = ComputeRimGeometry(linkage, theta);
  // 100 m away: the nearest point's normal is within 0.02 deg of `down` (10 m: 0.2 deg).
  const RimProjection pr = ProjectOntoRim(geom, beta, Vec2(100.0 * down));
  TyrePoint tp;
  tp.segment = pr.segment;
  tp.alpha_rad = pr.alpha_rad;
  tp.rp = EvaluateRimPoint(geom, pr.segment, pr.alpha_rad, beta);
  const Eigen::Vector3d p_B = p_BoH_B + Eigen::Vector3d(tp.rp.p_H.x(), 0.0, tp.rp.p_H.y());
  tp.z_W = n_B.dot(p_B);
  return tp;
}

}  // namespace legwheel
