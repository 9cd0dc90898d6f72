// Internal: shared set-up of the project's own btMultiBodyConstraint rows (planar pins, the hip
// weld, the theta0 stop), so each constraint only writes its Jacobian and error.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace legwheel::sim::detail {

/// Appends a row of `owner` for its degree of freedom `dof_index` with every rigid-body term
/// cleared (multibody-only row); the caller fills the Jacobian and the error. No allocation
/// beyond the solver's row pool.
inline btMultiBodySolverConstraint& AddMultiBodyRow(btMultiBodyConstraintArray& rows,
                                                    const btMultiBodyJacobianData& data,
                                                    btMultiBodyConstraint* owner, int dof_index) {
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_orgConstraint = owner;
  row.m_orgDofIndex = dof_index;
  row.m_relpos1CrossNormal.setZero();
  row.m_contactNormal1.setZero();
  row.m_relpos2CrossNormal.setZero();
  row.m_contactNormal2.setZero();
  row.m_angularComponentA.setZero();
  row.m_angularComponentB.setZero();
  row.m_solverBodyIdA = data.m_fixedBodyId;
  row.m_solverBodyIdB = data.m_fixedBodyId;
  return row;
}

/// Island of link `link` of `body` (-1 = base), or -1 without a collider.
inline int LinkIslandId(const btMultiBody* body, int link) {
  const btMultiBodyLinkCollider* c =
      link < 0 ? body->getBaseCollider() : body->getLink(link).m_collider;
  return c ? c->getIslandTag() : -1;
}

}  // namespace legwheel::sim::detail
