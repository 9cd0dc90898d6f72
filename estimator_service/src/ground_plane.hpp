// The ground under the robot, from the legs' kinematics alone (the estimator is never told the
// terrain): a plane z = z0 + g_x x + g_y y through the stance legs' tyre points in {W'}
// (world-aligned from the estimated roll/pitch, origin the body COM), fitted by exponentially
// forgotten least squares. Internal to the estimator. Used where the estimator needs "the
// point of a leg that touches the ground": the tyre point lowest along the ground normal, not
// along the world vertical (on an 8 deg slope the two are 8 deg apart on a rim, 17 mm).
#pragma once

#include <Eigen/Core>
#include <array>

#include "legwheel/estimator/dynamics.hpp"
#include "stop_fallback.hpp"

namespace legwheel {

/// Plane fit of the stance legs' tyre points. Fixed size, no allocation.
class GroundPlaneEstimator {
 public:
  GroundPlaneEstimator() = default;
  /// time_constant_s > 0: forgetting of the fit, s (0: off, the normal stays world-vertical);
  /// dt_s: period of Update calls, s; max_slope_rad: |slope| clamp along each axis, rad.
  GroundPlaneEstimator(double time_constant_s, double dt_s, double max_slope_rad);
  /// Back to flat ground (normal = world vertical), fit forgotten.
  void Reset();
  /// p_W: latest tyre point of each leg in {W'}, m; use[k]: leg k touches the ground. With
  /// fewer than two such legs nothing is learnt from this call (the fit is still forgotten).
  void Update(const std::array<Eigen::Vector3d, kNumLegs>& p_W,
              const std::array<bool, kNumLegs>& use);
  /// Upward unit normal of the fitted plane in {W'} ((0, 0, 1) until something is learnt).
  const Eigen::Vector3d& normal_W() const { return n_W_; }

 private:
  double alpha_ = 0.0, max_tan_ = 0.0;
  bool enabled_ = false;
  Eigen::Matrix2d A_ = Eigen::Matrix2d::Zero();  ///< forgotten sum of d d^T, m^2
  Eigen::Vector2d b_ = Eigen::Vector2d::Zero();  ///< forgotten sum of d dz, m^2
  Eigen::Vector3d n_W_ = Eigen::Vector3d::UnitZ();
};

/// The tyre point of the leg with hip p_BoH_B ({B}, m) at (theta, beta) lowest along the
/// downward direction -n_B (n_B: upward ground normal in {B}, unit): the rim point nearest a
/// far point along -n_B from the hip (ProjectOntoRim in the leg plane). z_W of the result is its
/// height along n_B from the body COM, m. No allocation.
TyrePoint TyrePointAlongNormal(const LinkageGeometry& linkage, const Eigen::Vector3d& p_BoH_B,
                               double theta, double beta, const Eigen::Vector3d& n_B);

}  // namespace legwheel
