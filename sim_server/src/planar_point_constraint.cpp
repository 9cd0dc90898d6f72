#include "planar_point_constraint.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace legwheel::sim {

PlanarPointConstraint::PlanarPointConstraint(btMultiBody* body, int link_a, int link_b,
                                             const btVector3& pivot_A, const btVector3& pivot_B,
                                             double max_impulse_ns)
    : btMultiBodyConstraint(body, nullptr, link_a, -1, 2, false,
                            MULTIBODY_CONSTRAINT_POINT_TO_POINT),
      pivot_A_(pivot_A),
      pivot_B_(pivot_B),
      link_b_(link_b),
      jac_a_(body->getNumDofs() + 6),
      jac_b_(body->getNumDofs() + 6) {
  m_maxAppliedImpulse = max_impulse_ns;
  finalizeMultiDof();
}

void PlanarPointConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int PlanarPointConstraint::getIslandIdA() const {
  const btMultiBodyLinkCollider* c = m_bodyA->getLink(m_linkA).m_collider;
  return c ? c->getIslandTag() : -1;
}

int PlanarPointConstraint::getIslandIdB() const { return getIslandIdA(); }

void PlanarPointConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                                 btMultiBodyJacobianData& data,
                                                 const btContactSolverInfo& info) {
  const btVector3 p_A_W = m_bodyA->localPosToWorld(m_linkA, pivot_A_);
  const btVector3 p_B_W = m_bodyA->localPosToWorld(link_b_, pivot_B_);
  const int ndof = m_bodyA->getNumDofs() + 6;
  const btMatrix3x3 R_WBase(m_bodyA->getWorldToBaseRot().inverse());
  const btVector3 zero(0, 0, 0);
  for (int i = 0; i < 2; ++i) {
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = i;
    row.m_relpos1CrossNormal.setZero();
    row.m_contactNormal1.setZero();
    row.m_relpos2CrossNormal.setZero();
    row.m_contactNormal2.setZero();
    row.m_angularComponentA.setZero();
    row.m_angularComponentB.setZero();
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    const btVector3 n_W = -R_WBase.getColumn(i == 0 ? 0 : 2);
    const double pos_error = (p_A_W - p_B_W).dot(n_W);
    m_bodyA->fillConstraintJacobianMultiDof(m_linkA, p_A_W, zero, n_W, jac_a_.data(),
                                            data.scratch_r, data.scratch_v, data.scratch_m);
    m_bodyA->fillConstraintJacobianMultiDof(link_b_, p_B_W, zero, n_W, jac_b_.data(),
                                            data.scratch_r, data.scratch_v, data.scratch_m);
    for (int k = 0; k < ndof; ++k) jac_a_[k] -= jac_b_[k];
    fillMultiBodyConstraint(row, data, jac_a_.data(), nullptr, zero, n_W, p_A_W, p_B_W, pos_error,
                            info, -m_maxAppliedImpulse, m_maxAppliedImpulse);
  }
}

double PlanarPointConstraint::ErrorM() const {
  return (m_bodyA->localPosToWorld(m_linkA, pivot_A_) -
          m_bodyA->localPosToWorld(link_b_, pivot_B_))
      .length();
}

}  // namespace legwheel::sim
