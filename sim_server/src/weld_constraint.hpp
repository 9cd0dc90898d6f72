// Rigid weld of one multibody's base to another multibody's base (a leg's hip mount to the
// robot body): 3 linear + 3 angular rows (Bullet's btMultiBodyFixedConstraint takes a
// btRigidBody or links; this one is between two bases and keeps the rows minimal). The base
// Jacobians are written directly (Bullet's generic fillConstraintJacobianMultiDof visits every
// link of the leg even for a base point).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace legwheel::sim {

class WeldConstraint final : public btMultiBodyConstraint {
 public:
  /// Welds base of `a` at pivot_A (in a's base frame) to base of `b` at pivot_B (in b's base
  /// frame), with the frames' current relative rotation R_AB = identity assumed.
  WeldConstraint(btMultiBody* a, btMultiBody* b, const btVector3& pivot_A, const btVector3& pivot_B,
                 double max_impulse_ns);

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  btVector3 pivot_A_, pivot_B_;
  std::vector<btScalar> jac_a_, jac_b_;  // scratch, sized once (no allocation per step)
};

}  // namespace legwheel::sim
