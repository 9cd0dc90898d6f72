// Exact search of a product of candidate sets (internal to legwheel_estimator).
//
// Problem: given n in 1..4 sets of candidates, each candidate c of set i a 4-vector w_i(c)
// (the scaled rows of eq. 17) and a penalty q_i(c) >= 0 (the priors), and a target t (the
// scaled body wrench), find the index tuple (c_0, ..., c_{n-1}) minimising
//   |t - sum_i w_i(c_i)|^2 + sum_i q_i(c_i)                                  (eq. 18)
// Ties go to the lexicographically first tuple. Nothing here knows about the robot: the
// Localiser builds the sets, this file only searches them.
//  - BruteForceSearch: all N^n combinations (the paper's method, the reference).
//  - FastSearch: exact depth-first branch and bound over a binary tree of each set (nodes hold
//    the bounding box of their candidates' w); a product of nodes is pruned when the distance
//    from t to the Minkowski sum of its boxes, plus the smallest penalties (a lower bound of
//    every leaf cost below it), exceeds the best cost found. With an incumbent of cost U, a
//    pre-pass first drops every candidate c of set i with
//    dist^2(t - w_i(c), sum_{j != i} box_j) + penalties > U, repeated while boxes shrink, then,
//    while the product of the set sizes is large, every candidate that no candidate of its
//    widest partner set keeps under U. The tree search runs on the survivors (original indices
//    kept, so ties resolve as in the brute force); few remaining combinations are scanned
//    directly. Leaf costs are summed in the same order as the brute force's, so both return
//    the same minimiser and the same cost, bit for bit.
// Allocation-free: all storage lives in fixed-size arrays (CandidateSet, SearchScratch).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "legwheel/rim.hpp"
#include "legwheel/types.hpp"

namespace legwheel {

/// Candidate contributions of one leg, scaled rows. Fixed capacity.
struct CandidateSet {
  int size = 0;
  std::array<Eigen::Vector4d, kMaxRimCandidates> w;   ///< scaled W_i of each valid candidate
  std::array<double, kMaxRimCandidates> penalty;      ///< prior cost of each (priors squared)
  std::array<int16_t, kMaxRimCandidates> grid_index;  ///< index into the leg's RimGrid
};

/// Scratch of FastSearch (no allocation per call).
struct SearchScratch {
  struct Node {
    Eigen::Vector4d bmin, bmax;  // bounding box of the node's candidates (scaled W_i)
    int lo = 0, hi = 0;          // candidate index range [lo, hi)
    int left = -1, right = -1;   // children (-1: leaf)
    double width = 0.0;          // largest box extent
    double pmin = 0.0;           // smallest penalty of the node's candidates
  };
  static constexpr int kMaxNodes = 2 * kMaxRimCandidates;
  std::array<std::array<Node, kMaxNodes>, kNumLegs> tree;
  std::array<int, kNumLegs> num_nodes{};
  struct Entry {
    Eigen::Vector4d sum_lo, sum_hi;  // Minkowski sum of the boxes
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
};

/// The canonical cost of a sum s against target t (scaled rows), used by both searches; the
/// candidates' penalties are added to it in set order.
inline double SearchCost(const Eigen::Vector4d& t, const Eigen::Vector4d& s) {
  const double r0 = t[0] - s[0], r1 = t[1] - s[1], r2 = t[2] - s[2], r3 = t[3] - s[3];
  return r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3;
}

/// Exhaustive search: sets[0..n-1] (n in 1..4, each size >= 1), target t. Writes the chosen
/// candidate index of each set to best[] and returns the minimum cost.
double BruteForceSearch(const CandidateSet* const* sets, int n, const Eigen::Vector4d& t,
                        std::array<int, kNumLegs>* best);

/// Exact branch and bound: same contract and same result as BruteForceSearch.
/// incumbent: candidate indices of a known combination (or nullptr); it bounds the optimum
/// from above and only speeds the search up (the closer to the optimum, the fewer visits).
/// Returns +inf (best = -1) if no combination reaches the incumbent's cost.
double FastSearch(const CandidateSet* const* sets, int n, const Eigen::Vector4d& t,
                  SearchScratch* scratch, std::array<int, kNumLegs>* best,
                  const std::array<int, kNumLegs>* incumbent);

}  // namespace legwheel
