// What is read off the built robot: motor angles, theta and beta, the loop-closure error, the
// stop state, joint points and energy (see robot_parts.hpp).
#include "robot_parts.hpp"

#include <algorithm>

namespace legwheel::sim {

void ReadMotor(const LegParts& lp, int k, double* phi, double* phidot) {
  const int link = k == 0 ? kCrankR : kCrankL;
  *phi = (k == 0 ? lp.phi0_R : lp.phi0_L) + lp.mb->getJointPos(link);
  *phidot = lp.mb->getJointVel(link);
}

LegAngles TrueAngles(const LegParts& lp, double theta0_rad) {
  double pr, pl, v;
  ReadMotor(lp, 0, &pr, &v);
  ReadMotor(lp, 1, &pl, &v);
  return ToLegAngles({pr, pl}, theta0_rad);
}

double ClosureErrorM(const RobotParts& parts) {
  double e = 0.0;
  for (const LegParts& lp : parts.legs) {
    for (const PlanarPointConstraint* c : lp.closures) e = std::max(e, c->ErrorM());
  }
  return e;
}

StopState ReadStops(const RobotParts& parts) {
  StopState s;
  for (const LegParts& lp : parts.legs) {
    for (const ThetaStopConstraint* st : lp.stops) s.on_stop = s.on_stop || (st && st->Engaged());
    s.wheel = s.wheel || (lp.stops[0] && lp.stops[0]->Engaged());
  }
  return s;
}

LegPoints LegPointsH(const LegParts& lp) {
  const btTransform X_HW = lp.mb->getBaseWorldTransform().inverse();
  LegPoints out;
  for (int side = 0; side < 2; ++side) {
    std::array<Vec2, 10> p;
    for (int i = 0; i < 10; ++i) {
      const auto& [link, p_L] = lp.points[side][i];
      const btVector3 p_H = X_HW * lp.mb->localPosToWorld(link, p_L);
      p[i] = Vec2(p_H.x(), p_H.z());
    }
    out.side[side] = SidePoints{p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9]};
  }
  return out;
}

double LegEnergyJ(const LegParts& lp, double gravity_mps2) {
  const btMultiBody* mb = lp.mb;
  btVector3 omega[kNumLinks + 1], vel[kNumLinks + 1];
  mb->compTreeLinkVelocities(omega, vel);
  const double g = gravity_mps2;
  double e = 0.0;
  for (int k = 0; k < kNumLinks; ++k) {
    const btMultibodyLink& l = mb->getLink(k);
    const btVector3& w = omega[k + 1];
    const btVector3& I = l.m_inertiaLocal;
    e += 0.5 * l.m_mass * vel[k + 1].length2() +
         0.5 * (I.x() * w.x() * w.x() + I.y() * w.y() * w.y() + I.z() * w.z() * w.z());
    e += l.m_mass * g * mb->localPosToWorld(k, btVector3(0, 0, 0)).z();
  }
  return e;
}

}  // namespace legwheel::sim
