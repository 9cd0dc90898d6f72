// Builds the robot's body and its payload in the Bullet world (BuildBody, BuildPayload of
// robot_builder.hpp); the legs: leg_builder.cpp.
#include "robot_builder.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <cmath>
#include <stdexcept>

#include "weld_constraint.hpp"

namespace legwheel::sim {
namespace {

// Mass, kg, and principal moments of inertia about the COM in {B}, kg m^2, of the body's rigid
// multibody.
struct BodyInertia {
  double mass_kg = 0.0;
  btVector3 inertia;
};

// The description's body box minus the four hip mounts (each leg's base carries
// physics.hip_mount_mass_kg at its hip), x 1e6 when physics.fixed_body holds it in space. A
// payload is its own base welded to the body (BuildPayload).
BodyInertia BodyMassProperties(const RobotDescription& robot, const PhysicsConfig& physics) {
  const BodyModel& b = robot.body;
  const double m_mount = physics.hip_mount_mass_kg;
  const double i_mount = 1e-4;  // each hip mount's own inertia, kg m^2
  // The rigid body plus the four hip mounts make exactly the 19 kg box of the description.
  const double m_rest = b.mass_kg - kNumLegs * m_mount;
  if (m_rest <= 0.0) throw std::invalid_argument("hip_mount_mass too large for the body mass");
  Eigen::Vector3d I = b.BoxInertia();
  for (int i = 0; i < kNumLegs; ++i) {
    const Eigen::Vector3d& p = robot.p_BoH_B[i];
    I.x() -= m_mount * (p.y() * p.y() + p.z() * p.z()) + i_mount;
    I.y() -= m_mount * (p.x() * p.x() + p.z() * p.z()) + i_mount;
    I.z() -= m_mount * (p.x() * p.x() + p.y() * p.y()) + i_mount;
  }
  if (I.minCoeff() <= 0.0)
    throw std::invalid_argument("hip mounts carry more inertia than the body");
  BodyInertia out{m_rest, btVector3(I.x(), I.y(), I.z())};
  if (physics.fixed_body) {
    out.mass_kg *= 1e6;
    out.inertia *= 1e6;
  }
  return out;
}

}  // namespace

void BuildBody(const RobotDescription& robot, const PhysicsConfig& physics,
               const gaits::InitialPose& pose, double slope_rad, BulletWorld* world,
               RobotParts* parts) {
  const BodyModel& b = robot.body;
  const BodyInertia m = BodyMassProperties(robot, physics);
  auto shape = std::make_unique<btBoxShape>(
      btVector3(0.5 * b.size_m.x(), 0.5 * b.size_m.y(), 0.5 * b.size_m.z()));
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(0, 0, pose.body_height_m));
  if (slope_rad != 0.0) {
    // X_WS: the slope's frame (x up the slope), turned about y; the body stands in it.
    const btTransform X_WS(btQuaternion(btVector3(0, 1, 0), -slope_rad), btVector3(0, 0, 0));
    X = X_WS * X;
  }
  auto mb = std::make_unique<btMultiBody>(0, m.mass_kg, m.inertia, false, false);
  mb->finalizeMultiDof();
  mb->setBaseWorldTransform(X);
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  world->world->addMultiBody(mb.get());
  auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), -1);
  col->setCollisionShape(shape.get());
  col->setWorldTransform(X);
  col->setFriction(1.0);
  col->setRestitution(0.0);
  col->setActivationState(DISABLE_DEACTIVATION);
  col->setUserIndex(-1);
  world->world->addCollisionObject(col.get(), kGroupBody, kGroupTerrain);
  mb->setBaseCollider(col.get());
  world->colliders.push_back(std::move(col));
  parts->body = mb.get();
  parts->body_mass_kg = m.mass_kg;
  world->multibodies.push_back(std::move(mb));
  world->shapes.push_back(std::move(shape));
  parts->total_mass_kg = b.mass_kg + kNumLegs * robot.LegMass();
}

void BuildPayload(const PhysicsConfig& physics, const PayloadConfig& payload, BulletWorld* world,
                  RobotParts* parts) {
  if (payload.mass_kg <= 0.0) return;
  CheckPayloadAgainstRobot(payload, parts->total_mass_kg);
  if (physics.fixed_body) throw std::invalid_argument("a payload needs a free body");
  const auto& a = payload.size_m;  // a solid box's inertia
  const double k = payload.mass_kg / 12.0;
  const btVector3 inertia(k * (a[1] * a[1] + a[2] * a[2]), k * (a[0] * a[0] + a[2] * a[2]),
                          k * (a[0] * a[0] + a[1] * a[1]));
  auto mb = std::make_unique<btMultiBody>(0, payload.mass_kg, inertia, false, false);
  mb->finalizeMultiDof();
  const btVector3 p_BoP_B(payload.com_offset_m[0], payload.com_offset_m[1],
                          payload.com_offset_m[2]);
  const btTransform X_WB = parts->body->getBaseWorldTransform();
  const btTransform X_WP = X_WB * btTransform(btQuaternion::getIdentity(), p_BoP_B);
  mb->setBaseWorldTransform(X_WP);
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  world->world->addMultiBody(mb.get());
  // A base without a collider has its constraints skipped: a tiny one colliding with nothing.
  auto tiny = std::make_unique<btSphereShape>(0.001);
  auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), -1);
  col->setCollisionShape(tiny.get());
  col->setWorldTransform(X_WP);
  col->setActivationState(DISABLE_DEACTIVATION);
  col->setUserIndex(-1);
  world->world->addCollisionObject(col.get(), kGroupInert, 0);
  mb->setBaseCollider(col.get());
  auto weld =
      std::make_unique<WeldConstraint>(parts->body, mb.get(), p_BoP_B, btVector3(0, 0, 0), 1e3);
  world->world->addMultiBodyConstraint(weld.get());
  world->constraints.push_back(std::move(weld));
  world->colliders.push_back(std::move(col));
  world->shapes.push_back(std::move(tiny));
  world->multibodies.push_back(std::move(mb));
  parts->total_mass_kg += payload.mass_kg;
}

}  // namespace legwheel::sim
