// Loop closure of a planar linkage: a 2-row point-to-point constraint between two links of one
// btMultiBody, enforcing coincidence of two pivots only in the plane of the linkage (spanned
// by the x and z axes of the multibody's base). The tree's parallel revolute axes already keep
// the leg planar, so the lateral row of btMultiBodyPoint2Point is redundant and costs ~1/3 more.
// Both pins are on the same multibody, so each row is set up as a one-sided row with the
// relative Jacobian J_A - J_B: one inverse-inertia solve per row instead of two, and half the
// work per PGS iteration. The Jacobian is built directly from the parallel joint axes and the
// two short link chains (Bullet's generic fillConstraintJacobianMultiDof walks the whole tree
// twice per row).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace legwheel::sim {

class PlanarPointConstraint final : public btMultiBodyConstraint {
 public:
  /// pivot_A / pivot_B: the closing pin in the link frames of link_a / link_b of `body`.
  PlanarPointConstraint(btMultiBody* body, int link_a, int link_b, const btVector3& pivot_A,
                        const btVector3& pivot_B, double max_impulse_ns);

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

  /// Current closure error |p_A - p_B| in the world, m (needs up-to-date link transforms).
  double ErrorM() const;

 private:
  btVector3 pivot_A_, pivot_B_;
  int link_b_ = 0;
  std::vector<btScalar> jac_a_, jac_b_;  // scratch, sized once (no allocation per step)
  std::vector<int> chain_a_, chain_b_;   // link_a / link_b and their ancestors (tree order)
};

}  // namespace legwheel::sim
