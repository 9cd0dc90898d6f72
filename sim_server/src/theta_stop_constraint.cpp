#include "theta_stop_constraint.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "constraint_rows.hpp"

namespace legwheel::sim {
namespace {
constexpr double kEngageRad = 0.01;  // rows are made when the gap is below this
}

ThetaStopConstraint::ThetaStopConstraint(btMultiBody* body, int link_r, int link_l, double sign,
                                         double gap_offset, double max_impulse_ns)
    : btMultiBodyConstraint(body, nullptr, link_r, -1, 1, true, MULTIBODY_CONSTRAINT_LIMIT),
      link_l_(link_l),
      sign_(sign),
      gap_offset_(gap_offset),
      jac_(body->getNumDofs() + 6, 0.0) {
  m_maxAppliedImpulse = max_impulse_ns;
  finalizeMultiDof();
  // Joint-space Jacobian of phi_R - phi_L: the velocity vector is [omega, v, qdot...].
  jac_[6 + body->getLink(link_r).m_dofOffset] = sign;
  jac_[6 + body->getLink(link_l).m_dofOffset] = -sign;
}

void ThetaStopConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int ThetaStopConstraint::getIslandIdA() const { return detail::LinkIslandId(m_bodyA, m_linkA); }

double ThetaStopConstraint::Gap() const {
  return sign_ * (m_bodyA->getJointPos(m_linkA) - m_bodyA->getJointPos(link_l_)) + gap_offset_;
}

bool ThetaStopConstraint::Engaged() const { return Gap() <= kEngageRad; }

void ThetaStopConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                               btMultiBodyJacobianData& data,
                                               const btContactSolverInfo& info) {
  const double gap = Gap();
  if (gap > kEngageRad) {
    // No row this step: forget the impulse, or Bullet's articulated warm start re-applies a
    // stale one the next time the stop engages.
    internalSetAppliedImpulse(0, 0.0);
    return;
  }
  btMultiBodySolverConstraint& row = detail::AddMultiBodyRow(rows, data, this, 0);
  const btVector3 zero(0, 0, 0);
  // Penetration convention of Bullet: negative when violated; impulse >= 0 opens the gap.
  // Bullet applies the non-contact ERP (m_erp, stiff for the loop closures) to every
  // multibody constraint row; a unilateral stop behaves like a contact and needs the contact
  // ERP (m_erp2), or it bounces and pumps energy. Scale the error to get that.
  const double pos_error = info.m_erp > 0.0 ? gap * info.m_erp2 / info.m_erp : gap;
  fillMultiBodyConstraint(row, data, jac_.data(), nullptr, zero, zero, zero, zero, pos_error, info,
                          0.0, m_maxAppliedImpulse);
}

}  // namespace legwheel::sim
