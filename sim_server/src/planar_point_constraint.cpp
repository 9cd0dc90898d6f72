#include "planar_point_constraint.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

#include "constraint_rows.hpp"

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
  for (int l = link_a; l >= 0; l = body->getLink(l).m_parent) chain_a_.push_back(l);
  for (int l = link_b; l >= 0; l = body->getLink(l).m_parent) chain_b_.push_back(l);
}

void PlanarPointConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
}

int PlanarPointConstraint::getIslandIdA() const { return detail::LinkIslandId(m_bodyA, m_linkA); }

int PlanarPointConstraint::getIslandIdB() const { return getIslandIdA(); }

void PlanarPointConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                                 btMultiBodyJacobianData& data,
                                                 const btContactSolverInfo& info) {
  // Bullet's forwardKinematics() refreshed the cached link transforms at the start of this
  // step (the Jacobian below uses them too): cheaper than localPosToWorld's walk to the base.
  const btVector3 p_A_W = m_bodyA->getLink(m_linkA).m_cachedWorldTransform * pivot_A_;
  const btVector3 p_B_W = m_bodyA->getLink(link_b_).m_cachedWorldTransform * pivot_B_;
  const btMatrix3x3 R_WBase(m_bodyA->getWorldToBaseRot().inverse());
  const btVector3 zero(0, 0, 0);
  for (int i = 0; i < 2; ++i) {
    btMultiBodySolverConstraint& row = detail::AddMultiBodyRow(rows, data, this, i);
    const btVector3 n_W = -R_WBase.getColumn(i == 0 ? 0 : 2);
    const double pos_error = (p_A_W - p_B_W).dot(n_W);
    // d/dt (p_A - p_B) . n: base angular part (p_A - p_B) x n (the base linear parts cancel),
    // joint j on a chain: n . (axis_j x (p - pivot_j)), + for A's chain, - for B's.
    std::fill(jac_a_.begin(), jac_a_.end(), 0.0);
    const btVector3 w_base = (p_A_W - p_B_W).cross(n_W);
    jac_a_[0] = w_base.x();
    jac_a_[1] = w_base.y();
    jac_a_[2] = w_base.z();
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<int>& chain = pass == 0 ? chain_a_ : chain_b_;
      const btVector3& p_W = pass == 0 ? p_A_W : p_B_W;
      const double sign = pass == 0 ? 1.0 : -1.0;
      for (int l : chain) {
        const btMultibodyLink& link = m_bodyA->getLink(l);
        const btTransform& X_WL = link.m_cachedWorldTransform;
        const btVector3 pivot_W = X_WL * (-link.m_dVector);
        const btVector3 axis_W = X_WL.getBasis() * link.getAxisTop(0);
        jac_a_[6 + link.m_dofOffset] += sign * n_W.dot(axis_W.cross(p_W - pivot_W));
      }
    }
    fillMultiBodyConstraint(row, data, jac_a_.data(), nullptr, zero, n_W, p_A_W, p_B_W, pos_error,
                            info, -m_maxAppliedImpulse, m_maxAppliedImpulse);
  }
}

double PlanarPointConstraint::ErrorM() const {
  // The link colliders' transforms are the link frames, updated at the end of every step
  // (integrateTransforms) and at construction; every link has a collider.
  const btMultiBodyLinkCollider* a = m_bodyA->getLink(m_linkA).m_collider;
  const btMultiBodyLinkCollider* b = m_bodyA->getLink(link_b_).m_collider;
  if (a && b)
    return (a->getWorldTransform() * pivot_A_ - b->getWorldTransform() * pivot_B_).length();
  return (m_bodyA->localPosToWorld(m_linkA, pivot_A_) - m_bodyA->localPosToWorld(link_b_, pivot_B_))
      .length();
}

}  // namespace legwheel::sim
