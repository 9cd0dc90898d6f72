// A mechanical stop of the linkage's opening: theta >= theta_lo (the cranks may not pass each
// other) or theta <= theta_hi (full extension). One unilateral joint-space row on the two
// crank joints of a leg's multibody, created only when the stop is within reach.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <vector>

namespace legwheel::sim {

class ThetaStopConstraint final : public btMultiBodyConstraint {
 public:
  /// link_r / link_l: the crank links (1-DOF revolute). The stop holds
  /// sign * (q_r - q_l) + gap_offset >= 0 (sign +1: lower stop, -1: upper stop), rad.
  ThetaStopConstraint(btMultiBody* body, int link_r, int link_l, double sign, double gap_offset,
                      double max_impulse_ns);

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override { return getIslandIdA(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}
  /// Distance to the stop now, rad of (phi_R - phi_L), i.e. 2 |theta - theta_stop|.
  double Gap() const;
  /// True when the stop row is made (the gap is within its engage distance).
  bool Engaged() const;

 private:
  int link_l_;
  double sign_;
  double gap_offset_;
  std::vector<btScalar> jac_;
};

}  // namespace legwheel::sim
