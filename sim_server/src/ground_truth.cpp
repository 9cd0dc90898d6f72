// The ground truth from the simulation's state and contact manifolds (see ground_truth.hpp).
#include "ground_truth.hpp"

#include <algorithm>
#include <array>

#include "legwheel/rim.hpp"

namespace legwheel::sim {
namespace {

// The rim of a rim-terrain manifold (nullptr for any other pair); *rim_is_body0 says which
// body of the manifold it is.
const RimInfo* TerrainRim(const btPersistentManifold* man, bool* rim_is_body0) {
  const auto* r0 = static_cast<const RimInfo*>(man->getBody0()->getUserPointer());
  const auto* r1 = static_cast<const RimInfo*>(man->getBody1()->getUserPointer());
  const RimInfo* rim = r0 ? r0 : r1;
  const btCollisionObject* other = r0 ? man->getBody1() : man->getBody0();
  *rim_is_body0 = r0 != nullptr;
  return rim && other->getUserIndex() == kTagTerrain ? rim : nullptr;
}

// Per leg, the sums over its rim-terrain contact points with a positive normal force.
struct ContactSums {
  std::array<btVector3, kNumLegs> f_W;      // total contact force on the leg, N
  std::array<btVector3, kNumLegs> p_sum_W;  // sum of normal force x point, N m
  std::array<btVector3, kNumLegs> p_max_W;  // the point of the largest normal force, m
  std::array<double, kNumLegs> fn_sum{};    // total normal force, N
  std::array<double, kNumLegs> fn_max{};    // largest normal force of one point, N
};

void FillBodyAndJoints(const RobotDescription& robot, const RobotParts& parts, GroundTruth* t) {
  const btTransform X_WB = parts.body->getBaseWorldTransform();
  const btQuaternion q = X_WB.getRotation();
  const btVector3 v = parts.body->getBaseVel();
  const btVector3 w_B = X_WB.getBasis().transpose() * parts.body->getBaseOmega();
  for (int i = 0; i < 3; ++i) {
    t->p_WB[i] = X_WB.getOrigin()[i];
    t->v_WB_W[i] = v[i];
    t->w_WB_B[i] = w_B[i];
  }
  t->q_WB = {q.w(), q.x(), q.y(), q.z()};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles a = TrueAngles(parts.legs[leg], robot.linkage.theta0);
    t->theta_rad[leg] = a.theta_rad;
    t->beta_rad[leg] = a.beta_rad;
    t->legs[leg] = LegTruth{};
  }
}

// Sums every point of every rim-terrain manifold (impulse / dt) per leg; counts the points in
// t->legs[leg].num_points.
void SumContacts(btDispatcher* d, double dt, ContactSums* c, GroundTruth* t) {
  for (int i = 0; i < kNumLegs; ++i) c->f_W[i] = c->p_sum_W[i] = c->p_max_W[i] = btVector3(0, 0, 0);
  const int nm = d->getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    bool r0 = false;
    const RimInfo* rim = TerrainRim(man, &r0);
    if (!rim) continue;
    const double sign = r0 ? 1.0 : -1.0;
    for (int i = 0; i < man->getNumContacts(); ++i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      const double fn = pt.m_appliedImpulse / dt;
      if (fn <= 0.0) continue;
      const btVector3 f = sign *
                          (pt.m_normalWorldOnB * pt.m_appliedImpulse +
                           pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                           pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2) /
                          dt;
      const btVector3 p = r0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      c->f_W[rim->leg] += f;
      c->p_sum_W[rim->leg] += fn * p;
      c->fn_sum[rim->leg] += fn;
      t->legs[rim->leg].num_points += 1;
      if (fn > c->fn_max[rim->leg]) {
        c->fn_max[rim->leg] = fn;
        c->p_max_W[rim->leg] = p;
      }
    }
  }
}

// Per leg: whether all its loaded points lie within kPatch of its centre of pressure (one
// contact patch, e.g. two rims sharing the contact at a junction in wheel mode).
std::array<bool, kNumLegs> OnePatch(btDispatcher* d, const ContactSums& c) {
  constexpr double kPatch = 0.005;  // m
  std::array<bool, kNumLegs> one_patch;
  one_patch.fill(true);
  const int nm = d->getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    bool r0 = false;
    const RimInfo* rim = TerrainRim(man, &r0);
    if (!rim || c.fn_sum[rim->leg] <= 0.0) continue;
    const btVector3 cop = c.p_sum_W[rim->leg] / c.fn_sum[rim->leg];
    for (int i = 0; i < man->getNumContacts(); ++i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      if (pt.m_appliedImpulse <= 0.0) continue;
      const btVector3 p = r0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      if ((p - cop).length2() > kPatch * kPatch) one_patch[rim->leg] = false;
    }
  }
  return one_patch;
}

// A leg's contact from its sums: the point is the centre of pressure; the segment and alpha
// come from it when all points form one patch, else from the strongest point (separate
// contacts: the centre would lie between them).
void FillLegContact(const RobotDescription& robot, const TruthConfig& config, const LegParts& lp,
                    const ContactSums& c, bool one_patch, int leg, GroundTruth* t) {
  LegTruth& lt = t->legs[leg];
  lt.normal_force_n = c.fn_sum[leg];
  lt.contact = c.fn_sum[leg] > config.contact_threshold_n;
  for (int i = 0; i < 3; ++i) lt.f_contact_W[i] = c.f_W[leg][i];
  if (c.fn_sum[leg] <= 0.0) return;
  const btVector3 p = c.p_sum_W[leg] / c.fn_sum[leg];
  for (int i = 0; i < 3; ++i) lt.p_contact_W[i] = p[i];
  const btTransform X_WH = lp.mb->getBaseWorldTransform();
  const btVector3 p_H = X_WH.inverse() * p;
  lt.p_contact_H = {p_H.x(), p_H.z()};
  const btVector3 pm_H = X_WH.inverse() * (one_patch ? p : c.p_max_W[leg]);
  const double theta = std::clamp(t->theta_rad[leg], robot.linkage.theta0, robot.theta_max + 0.1);
  const RimGeometry geom = ComputeRimGeometry(robot.linkage, theta);
  const RimProjection pr = ProjectOntoRim(geom, t->beta_rad[leg], Vec2(pm_H.x(), pm_H.z()));
  lt.segment = pr.segment;
  lt.alpha_rad = pr.alpha_rad;
}

}  // namespace

void FillTruth(const RobotDescription& robot, const TruthConfig& config, double dt,
               const BulletWorld& world, const RobotParts& parts, GroundTruth* t) {
  FillBodyAndJoints(robot, parts, t);
  btDispatcher* d = world.world->getDispatcher();
  ContactSums sums;
  SumContacts(d, dt, &sums, t);
  const std::array<bool, kNumLegs> one_patch = OnePatch(d, sums);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    FillLegContact(robot, config, parts.legs[leg], sums, one_patch[leg], leg, t);
  }
}

}  // namespace legwheel::sim
