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
    const btScalar* a = A.getBufferPointer();
    for (int i = 0; i < n * n; ++i) a_[i] = a[i];
    b_.resize(n);
    x_.resize(n);
    lo_.resize(n);
    hi_.resize(n);
    dep_.resize(n);
    for (int i = 0; i < n; ++i) {
      lo_[i] = lo[i];
      hi_[i] = hi[i];
      b_[i] = b[i];
      x_[i] = x[i];
      dep_[i] = limit_dependency[i];
    }
    if (!btSolveDantzigLCP(n, &a_[0], &x_[0], &b_[0], &w_[0], 0, &lo_[0], &hi_[0], &dep_[0], scratch_)) {
      return false;
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(x_[i]) || std::abs(x_[i]) >= kAcceptableImpulse) return false;
    }
    for (int i = 0; i < n; ++i) x[i] = x_[i];
    return true;
  }

 private:
  static constexpr double kAcceptableImpulse = 1000.0;  // N s; above: failed, PGS fallback
  btAlignedObjectArray<btScalar> a_, b_, x_, w_, lo_, hi_;
  btAlignedObjectArray<int> dep_;
  btDantzigScratchMemory scratch_;
};

}  // namespace legwheel::sim::detail
