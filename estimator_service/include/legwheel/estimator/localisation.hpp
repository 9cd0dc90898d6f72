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
// (z: world height of the candidate, z_min: the leg's lowest grid point; the ground is
// below the robot, an obstacle costs its height) and continuity_weight * |p - p_prev|^2 (the
// contact point rolls, it does not jump, p_prev: the leg's point at the previous sample).
// Every prior is a per-candidate additive term, so both searches stay exact and agree.
//
// Searches (both exact on the same grid, same tie-break: the lexicographically first index
// tuple among equal costs):
//  - kBruteForce: all N^|C| combinations (the paper's method).
//  - kFast: depth-first branch and bound over a binary tree of each leg's candidate list
//    (nodes hold the bounding box of their candidates' scaled W_i); a product of nodes is
//    pruned when the distance from W_body to the Minkowski sum of the boxes (a lower bound of
//    every leaf cost below it) exceeds the best cost found. Exact, typically a few hundred
//    node visits instead of 9.2 million evaluations with four legs. The incumbent is seeded
//    with, per leg, the grid point nearest its previous contact point (if it was in stance at
//    the last sample) or its lowest grid point (this only speeds the search up; the result
//    is the same), then improved by coordinate descent (each leg in turn takes its best candidate
//    given the others, a few sweeps). With an incumbent
//    cost U, a pre-pass drops every candidate c of leg i with
//    dist^2(t - W_i(c), sum_{j != i} box_j) > U (no combination through it can reach U),
//    repeated while boxes shrink; the tree search runs on the survivors (original indices
//    kept, so ties resolve as in brute force). Nodes of <= 16 candidates whose partners are
//    all single candidates are scanned directly.
// Candidates whose J_p has sigma_min / sigma_max below min_jacobian_cond are skipped (their
// force is undefined, not large), and, with friction_cone_mu > 0, candidates whose force is not
// inside the friction cone about the inward surface normal (the ground can only push; this
// prunes about three quarters of the rim and removes unphysical minimisers). Refinement:
// Levenberg-Marquardt on all stance alphas jointly (forward-difference Jacobian of the 4-row
// residual), each alpha boxed to the neighbouring grid cells [alpha* - step, alpha* + step] and to
// its segment; a step is kept only if it lowers the cost.
#pragma once

#include <array>
#include <cstdint>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/rim.hpp"

namespace legwheel {

/// Candidate contributions of one leg, scaled rows. Fixed capacity.
struct CandidateSet {
  int size = 0;
  std::array<Vec4, kMaxRimCandidates> w;              ///< scaled W_i of each valid candidate
  std::array<double, kMaxRimCandidates> penalty;      ///< kappa F_t^2 of each (tangential prior)
  std::array<int16_t, kMaxRimCandidates> grid_index;  ///< index into the leg's RimGrid
};

/// Scratch of the exact searches (no allocation per call).
struct SearchScratch {
  struct Node {
    Vec4 bmin, bmax;            // bounding box of the node's candidates (scaled W_i)
    int lo = 0, hi = 0;         // candidate index range [lo, hi)
    int left = -1, right = -1;  // children (-1: leaf)
    double width = 0.0;         // largest box extent
    double pmin = 0.0;          // smallest penalty of the node's candidates
  };
  static constexpr int kMaxNodes = 2 * kMaxRimCandidates;
  std::array<std::array<Node, kMaxNodes>, kNumLegs> tree;
  std::array<int, kNumLegs> num_nodes{};
  struct Entry {
    Vec4 sum_lo, sum_hi;  // Minkowski sum of the boxes
    std::array<int16_t, kNumLegs> node;
    double pen;  // sum of the nodes' smallest penalties
    double lb;
  };
  static constexpr int kMaxStack = 256;  // depth-first: <= sum of tree depths + 1 entries
  std::array<Entry, kMaxStack> stack;
  std::array<CandidateSet, kNumLegs> filtered;  // candidates surviving the pre-pass
  std::array<std::array<int16_t, kMaxRimCandidates>, kNumLegs> original;  // their indices
  /// Orthogonal map into the frame the boxes are built in (distances are the same in every
  /// such frame; a frame aligned with the candidates' spread gives tighter boxes). Leaf costs
  /// are always summed in the original rows, so the result does not depend on it.
  Eigen::Matrix4d rotation = Eigen::Matrix4d::Identity();
  long visits = 0;  ///< nodes popped in the last fast search (diagnostics)
  int kept = 0;     ///< candidates kept by the pre-pass, all legs (diagnostics)
};

/// The canonical cost of a sum s against target t (scaled rows), used by both searches; the
/// candidates' penalties are added to it in leg order.
inline double SearchCost(const Vec4& t, const Vec4& s) {
  const double r0 = t[0] - s[0], r1 = t[1] - s[1], r2 = t[2] - s[2], r3 = t[3] - s[3];
  return r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3;
}

/// Exhaustive search: sets[0..n-1] (n in 1..4, each size >= 1), target t. Writes the chosen
/// candidate index of each set to best[] and returns the minimum cost.
double BruteForceSearch(const CandidateSet* const* sets, int n, const Vec4& t,
                        std::array<int, kNumLegs>* best);
/// Exact branch and bound: same contract and same result as BruteForceSearch.
/// incumbent: candidate indices of a known combination (or nullptr); it bounds the optimum
/// from above and only speeds the search up (the closer to the optimum, the fewer visits).
double FastSearch(const CandidateSet* const* sets, int n, const Vec4& t, SearchScratch* scratch,
                  std::array<int, kNumLegs>* best, const std::array<int, kNumLegs>* incumbent);

/// EvaluateRimPoint for every candidate of `grid` (same formulas, trigonometry shared along
/// each segment's lattice by angle addition). out: grid.size points.
void GridRimPoints(const RimGeometry& geom, const RimGrid& grid, double beta_rad, double step_rad,
                   RimPoint* out);

/// Input of one stance leg.
struct StanceLegInput {
  int leg = 0;
  double theta_rad = 0.0, beta_rad = 0.0;
  double tau_theta = 0.0, tau_beta = 0.0;  ///< estimated external generalized forces, N m
};

/// Result per stance leg.
struct LegContactPoint {
  RimSegment segment = RimSegment::kNone;
  double alpha_rad = 0.0;
  Eigen::Vector2d p_HoC_H{0, 0};      ///< contact point, hip frame (x, z), m
  Eigen::Vector3d p_BoC_B{0, 0, 0};   ///< contact point from the body COM, {B}, m
  Eigen::Vector2d f_contact_H{0, 0};  ///< contact force on the leg (F_x, F_z), hip axes, N
  bool valid = false;
};

struct LocalisationResult {
  std::array<LegContactPoint, kNumLegs> legs;  ///< indexed by leg, valid only for stance legs
  double grid_cost = 0.0;                      ///< weighted residual (eq. 18) at the grid minimiser
  double cost = 0.0;                           ///< after refinement
  bool ok = false;  ///< every stance leg had at least one valid candidate
};

/// Localiser: owns the per-leg grids and the search scratch. Construct once.
class Localiser {
 public:
  Localiser(const RobotDescription& robot, const DynamicsModel& model,
            const LocalisationConfig& config);
  /// Localises the stance legs (num in 0..4) against w_body (4: base rows of tau_hat) at the
  /// attitude (roll, pitch). Returns false (result->ok = false) when a leg has no valid
  /// candidate. No allocation.
  bool Solve(const StanceLegInput* legs, int num, const Vec4& w_body, double roll_rad,
             double pitch_rad, SearchMode mode, LocalisationResult* result);
  /// Unscaled W_i of a force f_H at hip-frame point p_H of `leg` (eq. 17 with attitude).
  Vec4 LegWrench(int leg, const Eigen::Vector2d& p_H, const Eigen::Vector2d& f_H) const;
  const LocalisationConfig& config() const { return config_; }
  /// Candidate sets of the last Solve (index = position in the stance list), for tests/bench.
  const CandidateSet& candidates(int k) const { return sets_[k]; }
  const RimGrid& grid(int k) const { return grids_[k]; }
  long last_visits() const { return scratch_.visits; }

 private:
  /// Force and scaled wrench of one candidate; false if J_p is near singular.
  bool Candidate(int k, RimSegment seg, double alpha, Vec4* w_scaled, Eigen::Vector2d* f_H,
                 RimPoint* rp, Vec4* prior) const;
  bool CandidateAt(int k, const RimPoint& rp, Vec4* w_scaled, Eigen::Vector2d* f_H,
                   Vec4* prior) const;
  double HeightW(int k, const Eigen::Vector2d& p_H) const;  // world z above the body COM
  /// Incumbent of the fast search in pick_ (candidate per stance slot): a seed per leg (the
  /// candidate nearest the previous contact point when warm_ok and the leg was in stance,
  /// else the lowest), improved by coordinate descent. False if a leg has no seed.
  bool SeedIncumbent(int num, const Vec4& t, bool warm_ok);
  double Refine(int n, const Vec4& t, std::array<Vec4, kNumLegs>* w,
                std::array<Vec4, kNumLegs>* prior, double cost);

  LinkageGeometry linkage_;
  DynamicsModel model_;
  LocalisationConfig config_;
  double step_rad_ = 0.0, upper_max_rad_ = 0.0;
  double sqrt_w_roll_ = 1.0, sqrt_w_pitch_ = 1.0;  // sqrt of W's torque entries
  double cond_ratio_ = 0.0;                        // threshold on |det J| / |J|_F^2
  double cone_cos_ = 0.0;                // cos of the friction cone half-angle (0: no cone test)
  double cone_cos2_ = 0.0;               // its square
  double sqrt_kt_ = 0.0;                 // sqrt of the tangential-force weight
  double sqrt_kh_ = 0.0;                 // sqrt of the height weight
  double sqrt_kp_ = 0.0;                 // sqrt of the continuity weight
  std::array<double, kNumLegs> zmin_{};  // lowest grid point of each stance slot, world z
  std::array<std::array<RimPoint, kMaxRimCandidates>, kNumLegs> points_;
  std::array<bool, kNumLegs> prev_valid_{};          // by leg: in stance at the last Solve
  std::array<Eigen::Vector2d, kNumLegs> prev_p_;     // by leg: last contact point, hip frame
  std::array<RimSegment, kNumLegs> prev_seg_leg_{};  // by leg: last segment
  std::array<double, kNumLegs> prev_alpha_leg_{};    // by leg: last alpha
  double cr_ = 1, sr_ = 0, cp_ = 1, sp_ = 0;         // attitude of the current Solve
  std::array<StanceLegInput, kNumLegs> in_;
  std::array<RimGeometry, kNumLegs> geom_;
  std::array<RimGrid, kNumLegs> grids_;
  std::array<CandidateSet, kNumLegs> sets_;
  std::array<double, kNumLegs> alpha_;  // current alpha per stance slot
  std::array<RimSegment, kNumLegs> seg_;
  SearchScratch scratch_;
  std::array<int, kNumLegs> pick_{};  // incumbent candidate per stance slot (fast search)
  // Warm start: the last Solve succeeded with this many legs (0: seed from the lowest points).
  int prev_num_ = 0;
};

}  // namespace legwheel
