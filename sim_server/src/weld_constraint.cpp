#include "weld_constraint.hpp"

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "constraint_rows.hpp"

namespace legwheel::sim {

WeldConstraint::WeldConstraint(btMultiBody* a, btMultiBody* b, const btVector3& pivot_A,
                               const btVector3& pivot_B, double max_impulse_ns)
    : btMultiBodyConstraint(a, b, -1, -1, 6, false, MULTIBODY_CONSTRAINT_FIXED),
      pivot_A_(pivot_A),
      pivot_B_(pivot_B),
      jac_a_(a->getNumDofs() + 6, 0.0),
      jac_b_(b->getNumDofs() + 6, 0.0) {
  m_maxAppliedImpulse = max_impulse_ns;
  finalizeMultiDof();
}

void WeldConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int WeldConstraint::getIslandIdA() const { return detail::LinkIslandId(m_bodyA, -1); }

int WeldConstraint::getIslandIdB() const { return detail::LinkIslandId(m_bodyB, -1); }

void WeldConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                          btMultiBodyJacobianData& data,
                                          const btContactSolverInfo& info) {
  const btVector3 p_A_W = m_bodyA->localPosToWorld(-1, pivot_A_);
  const btVector3 p_B_W = m_bodyB->localPosToWorld(-1, pivot_B_);
  const btMatrix3x3 R_WA(m_bodyA->getWorldToBaseRot().inverse());
  const btMatrix3x3 R_WB(m_bodyB->getWorldToBaseRot().inverse());
  btVector3 angle_diff;
  btGeneric6DofSpring2Constraint::matrixToEulerXYZ(R_WA.transpose() * R_WB, angle_diff);
  const btVector3 zero(0, 0, 0);
  const btVector3 r_A = p_A_W - m_bodyA->getBasePos(), r_B = p_B_W - m_bodyB->getBasePos();
  // Base-only Jacobians, velocity order [omega, v, qdot] in {W}: a linear row along n is
  // [r x n, n], an angular row about a is [a, 0]; body B's row has the opposite sign.
  auto set = [](std::vector<btScalar>& jac, const btVector3& w, const btVector3& v) {
    for (int k = 0; k < 3; ++k) {
      jac[k] = w[k];
      jac[3 + k] = v[k];
    }
  };
  for (int i = 0; i < 6; ++i) {
    btMultiBodySolverConstraint& row = detail::AddMultiBodyRow(rows, data, this, i);
    if (i < 3) {
      btVector3 n(0, 0, 0);
      n[i] = 1.0;
      set(jac_a_, r_A.cross(n), n);
      set(jac_b_, -r_B.cross(n), -n);
      fillMultiBodyConstraint(row, data, jac_a_.data(), jac_b_.data(), zero, n, p_A_W, p_B_W,
                              (p_A_W - p_B_W).dot(n), info, -m_maxAppliedImpulse,
                              m_maxAppliedImpulse);
    } else {
      const btVector3 a = R_WA.getColumn(i - 3);
      set(jac_a_, a, zero);
      set(jac_b_, -a, zero);
      fillMultiBodyConstraint(row, data, jac_a_.data(), jac_b_.data(), a, zero, p_A_W, p_B_W,
                              angle_diff[i - 3], info, -m_maxAppliedImpulse, m_maxAppliedImpulse,
                              true);
    }
  }
}

}  // namespace legwheel::sim
