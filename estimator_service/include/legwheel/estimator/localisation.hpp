// Contact point localisation (paper eqs. 13-18) over the five rim segments.
//
// For each stance leg i and candidate rim point P(segment, alpha) of the 5 deg grid
// (MakeRimGrid): the leg's estimated generalized force tau_eta = (tau_theta, tau_beta) is mapped
// to the motors, tau_Phi = J_Phi^T tau_eta (eq. 13, J_Phi = d(theta, beta)/d(phi_R, phi_L)),
// then F_p = J_p^-T tau_Phi with J_p = dP/dPhi (eq. 14), a force (F_x, F_z) in the hip frame
// (axes of {B}). Its contribution to the base rows of the generalized force is eq. (17) with
// the attitude kept:
//   W_i = [ (R F)_x, (R F)_z, y F_z, cos(roll)(z F_x - x F_z) + sin(roll) y F_x ]
// with (x, y, z) the point in {B} and R = R_W'B; at zero roll and pitch this is exactly
// [F_x, F_z, y F_z, z F_x - x F_z] of the paper. The residual is
//   gamma = W_body - sum_i W_i,   cost = gamma^T diag(1, 1, w_r, w_p) gamma     (eq. 18)
// and is computed on rows pre-scaled by sqrt(diag(1, 1, w_r, w_p)) (the paper: w_r = w_p = w;
// here the roll row, the noisier one, gets less weight than the pitch row). One addition to eq. 18
// (tangential_force_weight kappa, 0 = the paper's cost): + kappa sum_i F_t,i^2, the squared
// tangential component of each candidate force. On a small tyre (the toe) every point on the
// force's line of action explains the wrench equally well; the prior picks the point whose
// normal carries the force (small friction), which is what the ground does. Two more
// optional priors of the same additive form (0 = off): height_weight * max(0, z - z_min)^2
// (z: height of the candidate along the ground normal, SetGroundNormal, by default the world
// vertical; z_min: the leg's lowest grid point; the ground is
// below the robot, an obstacle costs its height) and continuity_weight * |p - p_prev|^2 (the
// contact point rolls, it does not jump, p_prev: the leg's point at the previous sample).
// A fourth (still_weight, 0 = off): on rigid ground without slip the rim's material point at
// the contact stays put in the world, whether the rim rolls on a tread or pivots on an edge,
// while the points beside it turn with the leg. Over a window the candidate's material point
// moved by e = d_hip + J_eta (dtheta, dbeta) + dpitch x p (hip frame, linearised; d_hip: the
// hip's displacement from the other stance legs, StanceLegInput), cost
// still_gain still_weight min(|e|, cap)^2.
// Every prior is a per-candidate additive term, so both searches stay exact and agree.
//
// Searches (both exact on the same grid, same tie-break: the lexicographically first index
// tuple among equal costs; the search itself lives in src/grid_search.hpp):
//  - kBruteForce: all N^|C| combinations (the paper's method).
//  - kFast: depth-first branch and bound over a binary tree of each leg's candidate list
//    (nodes hold the bounding box of their candidates' scaled W_i), typically a few hundred
//    node visits instead of 9.2 million evaluations with four legs. The incumbent is seeded
//    with, per leg, the grid point nearest its previous contact point (if it was in stance at
//    the last sample) or its lowest grid point (this only speeds the search up; the result
//    is the same), then improved by coordinate descent (each leg in turn takes its best
//    candidate given the others, a few sweeps); with it a pre-pass drops every candidate that
//    cannot reach its cost before the tree search.
// Candidates whose J_p has sigma_min / sigma_max below min_jacobian_cond are skipped (their
// force is undefined, not large), and, with friction_cone_mu > 0, candidates whose force is not
// inside the friction cone about the inward surface normal (the ground can only push; this
// prunes about three quarters of the rim and removes unphysical minimisers). Refinement:
// Levenberg-Marquardt on all stance alphas jointly (forward-difference Jacobian of the 4-row
// residual), each alpha boxed to the neighbouring grid cells [alpha* - step, alpha* + step] and to
// its segment; a step is kept only if it lowers the cost.
#pragma once

#include <array>
#include <memory>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/estimator.hpp"

namespace legwheel {

struct CandidateSet;  // internal (src/grid_search.hpp)

/// Input of one stance leg.
struct StanceLegInput {
  int leg = 0;
  double theta_rad = 0.0, beta_rad = 0.0;
  double tau_theta = 0.0, tau_beta = 0.0;  ///< estimated external generalized forces, N m
  /// Stillness prior (still_weight): its weight multiplier for this leg, 0 = no term. Over the
  /// last still_window_s the leg's angles changed by (dtheta, dbeta), the body turned by
  /// dpitch about its y axis, and the hip moved by d_hip_B relative to the world ((x, z) in
  /// the body axes, as the other stance legs' contact points tell).
  double still_gain = 0.0;
  double dtheta_rad = 0.0, dbeta_rad = 0.0, dpitch_rad = 0.0;
  Eigen::Vector2d d_hip_B{0, 0};  ///< m
};

/// Result per stance leg.
struct LegContactPoint {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
  Eigen::Vector2d p_HoC_H{0, 0};      ///< contact point, hip frame (x, z), m
  Eigen::Vector3d p_BoC_B{0, 0, 0};   ///< contact point from the body COM, {B}, m
  Eigen::Vector2d f_contact_H{0, 0};  ///< contact force on the leg (F_x, F_z), hip axes, N
  Mat2 J_eta = Mat2::Zero();          ///< dp_HoC_H/d(theta, beta) of that material point, m/rad
  bool valid = false;
};

struct LocalisationResult {
  std::array<LegContactPoint, kNumLegs> legs;  ///< indexed by leg, valid only for stance legs
  double grid_cost = 0.0;                      ///< weighted residual (eq. 18) at the grid minimiser
  double cost = 0.0;                           ///< after refinement
  bool ok = false;  ///< every stance leg had at least one valid candidate
};

/// Localiser: owns the per-leg grids and the search scratch (allocated once, at
/// construction). Construct once; not thread-safe.
class Localiser {
 public:
  Localiser(const RobotDescription& robot, const DynamicsModel& model,
            const LocalisationConfig& config);
  ~Localiser();
  Localiser(const Localiser&) = delete;
  Localiser& operator=(const Localiser&) = delete;
  Localiser(Localiser&&) noexcept;
  Localiser& operator=(Localiser&&) noexcept;

  /// Localises the stance legs (num in 0..4) against w_body (4: base rows of tau_hat) at the
  /// attitude (roll, pitch). Returns false (result->ok = false) when a leg has no valid
  /// candidate. No allocation.
  bool Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll_rad,
             double pitch_rad, SearchMode mode, LocalisationResult* result);
  /// Unscaled W_i of a force f_H at hip-frame point p_H of `leg` (eq. 17) at the attitude of
  /// the last Solve.
  Vec4 LegWrench(int leg, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f_H) const;
  /// The upward unit ground normal in {W'} that "lowest" and "height" refer to (height prior,
  /// search seed) from the next Solve on; default and after construction the world vertical.
  void SetGroundNormal(const Eigen::Vector3d& n_W);
  const LocalisationConfig& config() const;
  /// Tests only: candidate set of the last Solve (k = position in the stance list); the type
  /// is internal (src/grid_search.hpp).
  const CandidateSet& candidates(int k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace legwheel
