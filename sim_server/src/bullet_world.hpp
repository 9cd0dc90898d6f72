// Internal: the Bullet world of the simulation. Owns the collision configuration, dispatcher,
// broadphase, both constraint solvers (PGS with warm-started friction rows, and the direct
// Dantzig MLCP solver), the world itself and everything added to it (shapes, terrain objects,
// colliders, constraints, multibodies), and removes it all from the world before destruction.
// The world subclass drops rim contact points on the inner end caps of the rim hull before the
// solver sees them (what it needs to know about a rim collider: RimInfo).
#pragma once

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>

#include <memory>
#include <vector>

#include "arc_shape.hpp"
#include "dantzig_solver.hpp"

namespace legwheel::sim {

// Collision filter groups.
constexpr int kGroupTerrain = 1, kGroupBody = 2, kGroupRim = 4, kGroupInert = 8;
// User index of every terrain collision object (tells the truth which pairs are rim-terrain).
constexpr int kTagTerrain = -2;

// What the contact filter and the truth need to know about a rim collider (its user pointer).
struct RimInfo {
  int leg = 0;
  int link = 0;
  const ArcShape* shape = nullptr;
  // Whether the round tyre cap beyond each arc end (0: start, 1: end of the span) is a real
  // contact surface. Both rims of a side end at their shared pin F; keeping one cap there
  // (the lower rim's) covers the corner F makes when theta > theta0 without a duplicate. The
  // upper rims' ends H are free ends (caps kept); at G only the right lower rim's cap is kept:
  // it is the toe.
  bool keep_cap[2] = {false, false};
  btVector3 end_L[2];
};

// A multibody world that drops rim contact points lying beyond an arc end where another rim
// continues (the inner end caps of the hull), before the solver sees them.
class LegwheelWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  void solveConstraints(btContactSolverInfo& info) override;

 private:
  void FilterRimContacts();
};

// Bullet warm-starts multibody contact normals and constraint rows (articulated warm
// starting) but restarts every friction row from zero each step, so the static friction that
// holds a standing robot has to be rebuilt by the PGS iterations every millisecond. This solver
// also starts the friction rows from `factor` x their previous impulses (directions come from
// btPlaneSpace1 of the contact normal, so they are the same from step to step); factor 0: off.
class WarmFrictionSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit WarmFrictionSolver(double factor) : factor_(factor) {}

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override;

 private:
  double factor_;
};

struct BulletWorld {
  /// An empty world with gravity (0, 0, -gravity_mps2) and the PGS solver installed; the solver
  /// settings are SolverSchedule's. friction_warmstart: WarmFrictionSolver's factor.
  BulletWorld(double gravity_mps2, double friction_warmstart);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<WarmFrictionSolver> solver;                    // PGS
  std::unique_ptr<detail::DantzigSolver> dantzig;                // direct: the MLCP's solver
  std::unique_ptr<btMultiBodyMLCPConstraintSolver> mlcp_solver;  // direct
  std::unique_ptr<LegwheelWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // terrain
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<std::unique_ptr<btMultiBody>> multibodies;
};

}  // namespace legwheel::sim
