// The Bullet world of the simulation: construction, teardown, the rim contact filter and the
// friction warm start (see bullet_world.hpp).
#include "bullet_world.hpp"

namespace legwheel::sim {
namespace {

// Whether a contact point at p_L (rim link frame) lies on a real contact surface of the rim.
bool KeepRimPoint(const RimInfo& rim, const btVector3& p_L) {
  const double a = rim.shape->RelativeAngle(p_L);
  constexpr double kTol = 1e-9;
  if (a >= -kTol && a <= rim.shape->span() + kTol) return true;
  const int nearer = (p_L - rim.end_L[0]).length2() <= (p_L - rim.end_L[1]).length2() ? 0 : 1;
  return rim.keep_cap[nearer];
}

}  // namespace

void LegwheelWorld::solveConstraints(btContactSolverInfo& info) {
  FilterRimContacts();
  btMultiBodyDynamicsWorld::solveConstraints(info);
}

void LegwheelWorld::FilterRimContacts() {
  btDispatcher* d = getDispatcher();
  const int n = d->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    const auto* r0 = static_cast<const RimInfo*>(man->getBody0()->getUserPointer());
    const auto* r1 = static_cast<const RimInfo*>(man->getBody1()->getUserPointer());
    if (!r0 && !r1) continue;
    for (int i = man->getNumContacts() - 1; i >= 0; --i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      const bool keep = (!r0 || KeepRimPoint(*r0, pt.m_localPointA)) &&
                        (!r1 || KeepRimPoint(*r1, pt.m_localPointB));
      if (!keep) man->removeContactPoint(i);
    }
  }
}

btScalar WarmFrictionSolver::solveGroupCacheFriendlySetup(
    btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
    btTypedConstraint** constraints, int num_constraints, const btContactSolverInfo& info,
    btIDebugDraw* debug) {
  const btScalar r = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
  if (factor_ <= 0.0) return r;
  const int dirs = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) ? 2 : 1;
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
    const btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[i];
    const auto* pt = static_cast<const btManifoldPoint*>(c.m_originalContactPoint);
    if (!pt || c.m_frictionIndex < 0) continue;
    for (int k = 0; k < dirs; ++k) {
      const int idx = c.m_frictionIndex + k;
      if (idx >= m_multiBodyFrictionContactConstraints.size()) break;
      btMultiBodySolverConstraint& f = m_multiBodyFrictionContactConstraints[idx];
      const double impulse =
          factor_ * (k == 0 ? pt->m_appliedImpulseLateral1 : pt->m_appliedImpulseLateral2);
      if (impulse == 0.0) continue;
      f.m_appliedImpulse = impulse;
      if (f.m_multiBodyA) {
        btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[f.m_jacAindex];
        f.m_multiBodyA->applyDeltaVeeMultiDof2(dv, impulse);
        applyDeltaVee(dv, impulse, f.m_deltaVelAindex, f.m_multiBodyA->getNumDofs() + 6);
      }
      if (f.m_multiBodyB) {
        btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[f.m_jacBindex];
        f.m_multiBodyB->applyDeltaVeeMultiDof2(dv, impulse);
        applyDeltaVee(dv, impulse, f.m_deltaVelBindex, f.m_multiBodyB->getNumDofs() + 6);
      }
    }
  }
  return r;
}

BulletWorld::BulletWorld(double gravity_mps2, double friction_warmstart) {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<WarmFrictionSolver>(friction_warmstart);
  world = std::make_unique<LegwheelWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                          collision_config.get());
  dantzig = std::make_unique<detail::DantzigSolver>();
  mlcp_solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(dantzig.get());
  world->setGravity(btVector3(0, 0, -gravity_mps2));
}

BulletWorld::~BulletWorld() {
  for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());
  for (auto& c : colliders) world->removeCollisionObject(c.get());
  for (auto& mb : multibodies) world->removeMultiBody(mb.get());
  for (auto& o : objects) world->removeCollisionObject(o.get());
}

}  // namespace legwheel::sim
