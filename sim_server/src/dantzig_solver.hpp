// Internal: Bullet's Dantzig MLCP solver (btDantzigSolver, same algorithm, btSolveDantzigLCP)
// without its per-call allocation: every work array is a member that keeps its capacity, so
// once the largest row count has been seen a solve allocates nothing (the 1 kHz step must not).
#pragma once

#include <BulletDynamics/MLCPSolvers/btDantzigLCP.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolverInterface.h>

#include <cmath>

namespace legwheel::sim::detail {

class DantzigSolver final : public btMLCPSolverInterface {
 public:
  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo,
                 const btVectorXu& hi, const btAlignedObjectArray<int>& limit_dependency,
                 int /*num_iterations*/, bool /*use_sparsity*/ = true) override {
    const int n = b.rows();
    if (n == 0) return true;
    w_.resize(n);
    a_.resize(n * n);
    b_.resize(n);
    x_.resize(n);
    lo_.resize(n);
    hi_.resize(n);
    dep_.resize(n);
    if (Solve(A, b, x, lo, hi, limit_dependency, unbounded_bilateral_)) {
      bool within = true;
      for (int i = 0; i < n && within && unbounded_bilateral_; ++i) {
        if (Free(limit_dependency[i], lo[i], hi[i])) within = x_[i] >= lo[i] && x_[i] <= hi[i];
      }
      if (within) return Accept(x);
    }
    // A bilateral row beyond its blow-up guard (or a failure): the bounded problem.
    return unbounded_bilateral_ && Solve(A, b, x, lo, hi, limit_dependency, false) && Accept(x);
  }

  /// Bilateral rows (lo < 0 < hi, no friction dependency: closures, welds) solved as unbounded:
  /// Bullet's LCP then factors them in one LDL^T block up front instead of pivoting them in one
  /// by one. Their bounds are only a blow-up guard: a solution outside them is re-solved with
  /// the bounds.
  void SetUnboundedBilateral(bool on) { unbounded_bilateral_ = on; }

 private:
  static bool Free(int dep, double lo, double hi) { return dep < 0 && lo < 0.0 && hi > 0.0; }
  bool Solve(const btMatrixXu& A, const btVectorXu& b, const btVectorXu& x, const btVectorXu& lo,
             const btVectorXu& hi, const btAlignedObjectArray<int>& dep, bool unbounded) {
    const int n = b.rows();
    const btScalar* a = A.getBufferPointer();
    for (int i = 0; i < n * n; ++i) a_[i] = a[i];
    for (int i = 0; i < n; ++i) {
      const bool free = unbounded && Free(dep[i], lo[i], hi[i]);
      lo_[i] = free ? -BT_INFINITY : lo[i];
      hi_[i] = free ? BT_INFINITY : hi[i];
      b_[i] = b[i];
      x_[i] = x[i];
      dep_[i] = dep[i];
    }
    if (!btSolveDantzigLCP(n, &a_[0], &x_[0], &b_[0], &w_[0], 0, &lo_[0], &hi_[0], &dep_[0],
                           scratch_)) {
      return false;
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(x_[i]) || std::abs(x_[i]) >= kAcceptableImpulse) return false;
    }
    return true;
  }
  bool Accept(btVectorXu& x) const {
    for (int i = 0; i < x.rows(); ++i) x[i] = x_[i];
    return true;
  }

  static constexpr double kAcceptableImpulse = 1000.0;  // N s; above: failed, PGS fallback
  btAlignedObjectArray<btScalar> a_, b_, x_, w_, lo_, hi_;
  btAlignedObjectArray<int> dep_;
  btDantzigScratchMemory scratch_;
  bool unbounded_bilateral_ = true;
};

}  // namespace legwheel::sim::detail
