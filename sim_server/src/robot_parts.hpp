// Internal: the robot as built in the Bullet world (robot_builder.hpp makes it): the body and,
// per leg, its multibody, constraints, colliders and rim descriptions, with the link numbering
// of a leg; and what is read off them: motor angles, theta and beta, the loop-closure error,
// the stop state, joint points, energy. The world owns every object; these are handles.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <array>
#include <utility>

#include "bullet_world.hpp"
#include "legwheel/linkage.hpp"
#include "legwheel/types.hpp"
#include "planar_point_constraint.hpp"
#include "theta_stop_constraint.hpp"

namespace legwheel::sim {

// Link indices inside one leg's btMultiBody (parents before children). Base = hip mount at O.
enum LinkId : int {
  kCrankR = 0,
  kAdeR,
  kDcR,
  kUpperRimR,
  kLowerRimR,
  kCrankL,
  kAdeL,
  kDcL,
  kUpperRimL,
  kLowerRimL,
  kNumLinks
};
constexpr int kLinksPerSide = kCrankL;
constexpr int kParent[kNumLinks] = {-1, kCrankR, kAdeR, kCrankR, kUpperRimR,
                                    -1, kCrankL, kAdeL, kCrankL, kUpperRimL};
/// The bar a link is, named by the right side's link of that bar (kUpperRimL -> kUpperRimR).
constexpr LinkId BarOf(int link) { return static_cast<LinkId>(link % kLinksPerSide); }
/// Whether a link is on the right side (0) of the linkage.
constexpr bool IsRight(int link) { return link < kLinksPerSide; }

struct LegParts {
  btMultiBody* mb = nullptr;
  btMultiBodyConstraint* mount = nullptr;
  std::array<PlanarPointConstraint*, 4> closures{};  // C right, C left, E, G
  std::array<ThetaStopConstraint*, 2> stops{};       // theta_min (may be null), theta_max
  std::array<btMultiBodyLinkCollider*, kNumLinks> colliders{};
  btMultiBodyLinkCollider* base_collider = nullptr;
  std::array<RimInfo, 4> rims;        // upper R, lower R, upper L, lower L
  double phi0_R = 0.0, phi0_L = 0.0;  // motor angles at zero joint angles, rad
  // Joint points (link, local position) for LegPointsH: per side A B C D E F G H U L.
  std::array<std::array<std::pair<int, btVector3>, 10>, 2> points;
};

struct RobotParts {
  btMultiBody* body = nullptr;  // the robot body: a multibody with no links
  double body_mass_kg = 0.0;    // simulated mass of `body`, kg
  double total_mass_kg = 0.0;   // body + 4 legs of the description, kg
  std::array<LegParts, kNumLegs> legs;
};

/// Motor k (0: phi_R, 1: phi_L) of a leg: angle *phi, rad, and rate *phidot, rad/s.
void ReadMotor(const LegParts& lp, int k, double* phi, double* phidot);
/// The leg's (theta, beta) from its motor angles, rad.
LegAngles TrueAngles(const LegParts& lp, double theta0_rad);
/// Largest loop-closure pin separation of the whole robot right now, m.
double ClosureErrorM(const RobotParts& parts);

/// Which mechanical stops hold a leg now.
struct StopState {
  bool on_stop = false;  // some leg rests on a stop (theta_min or theta_max)
  bool wheel = false;    // some leg rests on its theta_min stop (wheel mode)
};
StopState ReadStops(const RobotParts& parts);

/// Joint points of one leg from the link poses, in its hip frame, (x, z), m.
LegPoints LegPointsH(const LegParts& lp);
/// Kinetic + gravitational potential energy of the leg's ten bars (hip mount excluded), J.
double LegEnergyJ(const LegParts& lp, double gravity_mps2);

}  // namespace legwheel::sim
