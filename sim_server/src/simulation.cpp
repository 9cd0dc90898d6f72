#include "legwheel/sim/simulation.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "arc_shape.hpp"
#include "dantzig_solver.hpp"
#include "legwheel/mass_properties.hpp"
#include "legwheel/rim.hpp"
#include "planar_point_constraint.hpp"
#include "theta_stop_constraint.hpp"
#include "weld_constraint.hpp"

namespace legwheel::sim {
namespace {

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
constexpr int kParent[kNumLinks] = {-1, kCrankR, kAdeR, kCrankR, kUpperRimR,
                                    -1, kCrankL, kAdeL, kCrankL, kUpperRimL};

// Collision filter groups.
constexpr int kGroupTerrain = 1, kGroupBody = 2, kGroupRim = 4, kGroupInert = 8;
constexpr int kTagTerrain = -2;

btVector3 ToBt(const Vec2& p_xz) { return btVector3(p_xz.x(), 0.0, p_xz.y()); }

// What the contact filter and the truth need to know about a rim collider.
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
  void solveConstraints(btContactSolverInfo& info) override {
    FilterRimContacts();
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }

 private:
  static bool Keep(const RimInfo& rim, const btVector3& p_L) {
    const double a = rim.shape->RelativeAngle(p_L);
    constexpr double kTol = 1e-9;
    if (a >= -kTol && a <= rim.shape->span() + kTol) return true;
    const int nearer = (p_L - rim.end_L[0]).length2() <= (p_L - rim.end_L[1]).length2() ? 0 : 1;
    return rim.keep_cap[nearer];
  }
  void FilterRimContacts() {
    btDispatcher* d = getDispatcher();
    const int n = d->getNumManifolds();
    for (int m = 0; m < n; ++m) {
      btPersistentManifold* man = d->getManifoldByIndexInternal(m);
      const auto* r0 = static_cast<const RimInfo*>(man->getBody0()->getUserPointer());
      const auto* r1 = static_cast<const RimInfo*>(man->getBody1()->getUserPointer());
      if (!r0 && !r1) continue;
      for (int i = man->getNumContacts() - 1; i >= 0; --i) {
        const btManifoldPoint& pt = man->getContactPoint(i);
        const bool keep =
            (!r0 || Keep(*r0, pt.m_localPointA)) && (!r1 || Keep(*r1, pt.m_localPointB));
        if (!keep) man->removeContactPoint(i);
      }
    }
  }
};

// Bullet warm-starts multibody contact normals and constraint rows (articulated warm
// starting) but restarts every friction row from zero each step, so the static friction that
// holds a standing robot has to be rebuilt by the PGS iterations every millisecond. This solver
// also starts the friction rows from their previous impulses (directions come from
// btPlaneSpace1 of the contact normal, so they are the same from step to step).
class WarmFrictionSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit WarmFrictionSolver(double factor) : factor_(factor) {}

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override {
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

 private:
  double factor_;
};

struct LegParts {
  btMultiBody* mb = nullptr;
  btMultiBodyConstraint* mount = nullptr;
  std::array<PlanarPointConstraint*, 4> closures{};
  std::array<ThetaStopConstraint*, 2> stops{};  // theta_min (may be null), theta_max
  std::array<btMultiBodyLinkCollider*, kNumLinks> colliders{};
  btMultiBodyLinkCollider* base_collider = nullptr;
  std::array<RimInfo, 4> rims;        // upper R, lower R, upper L, lower L
  double phi0_R = 0.0, phi0_L = 0.0;  // motor angles at zero joint angles
  // Joint points (link, local position) for SimulatedLegPointsH: per side A B C D E F G H U L.
  std::array<std::array<std::pair<int, btVector3>, 10>, 2> points;
};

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

}  // namespace

struct Simulation::Impl {
  RobotDescription robot;
  SimConfig config;
  double dt = 0.001;
  double time_s = 0.0;
  double total_mass_kg = 0.0;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<WarmFrictionSolver> solver;
  std::unique_ptr<detail::DantzigSolver> dantzig;
  std::unique_ptr<btMultiBodyMLCPConstraintSolver> mlcp_solver;
  bool using_mlcp = false;
  void UseDirectSolver(bool direct);
  std::unique_ptr<LegwheelWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;  // terrain
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::vector<std::unique_ptr<btMultiBody>> multibodies;
  btMultiBody* body = nullptr;  // the robot body: a multibody with no links (owned below)
  double body_mass_kg = 0.0;    // simulated mass of `body`
  std::array<LegParts, kNumLegs> legs;

  // Motors.
  std::array<double, kNumMotors> integral{};
  std::array<double, kNumMotors> applied_nm{};
  std::array<double, kNumMotors> target_rad{};
  bool motors_enabled = true;

  // Adaptive solver iterations.
  int hold_steps_left = 0;
  double closure_error_m = 0.0;  // largest closure error after the last physics step
  double ComputeClosureErrorM() const;

  // Sensors.
  std::mt19937_64 rng;
  std::normal_distribution<double> unit{0.0, 1.0};
  btVector3 v_prev_W{0, 0, 0};

  void BuildWorld();
  void BuildTerrain();
  void BuildBody(const gaits::InitialPose& pose);
  void BuildLeg(int leg, const LegAngles& angles);
  void ReadMotor(int leg, int k, double* phi, double* phidot) const;
  LegAngles TrueAngles(int leg) const;
  void ApplyMotorTorques();
  void AdaptIterations(double closure_error_m);
  void FillSensors(SensorSample* s);
  void FillTruth(GroundTruth* t) const;
  double Noise(double sigma) { return sigma > 0.0 ? sigma * unit(rng) : 0.0; }
};

void Simulation::Impl::BuildWorld() {
  collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<WarmFrictionSolver>(config.physics.friction_warmstart);
  world = std::make_unique<LegwheelWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                          collision_config.get());
  // The direct (Dantzig MLCP) solver: physics.solver / stop_solver.
  dantzig = std::make_unique<detail::DantzigSolver>();
  mlcp_solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(dantzig.get());
  world->setGravity(btVector3(0, 0, -robot.gravity_mps2));
  btContactSolverInfo& info = world->getSolverInfo();
  const PhysicsConfig& p = config.physics;
  info.m_numIterations = p.solver_iterations;
  info.m_erp = p.erp_closure;
  info.m_erp2 = p.erp_contact;
  info.m_frictionERP = p.erp_friction;
  info.m_globalCfm = 0.0;
  info.m_splitImpulse = false;
  info.m_timeStep = dt;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;
  // Bullet warm-starts multibody rows (closures, welds, contacts) only with this flag; without
  // it every row restarts from zero each step.
  if (p.warmstart > 0.0) info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  info.m_articulatedWarmstartingFactor = p.warmstart;
  info.m_leastSquaresResidualThreshold = p.residual_threshold_ns * p.residual_threshold_ns;
  if (p.two_friction_directions) info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (p.solver == SolverKind::kDantzig) UseDirectSolver(true);
}

void Simulation::Impl::BuildTerrain() {
  const TerrainConfig& t = config.terrain;
  auto add = [&](std::unique_ptr<btCollisionShape> shape, const btTransform& X_W) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(X_W);
    obj->setFriction(t.friction);
    obj->setRestitution(t.restitution);
    obj->setRollingFriction(0.0);
    obj->setUserIndex(kTagTerrain);
    world->addCollisionObject(obj.get(), kGroupTerrain, kGroupBody | kGroupRim);
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
  };
  btTransform X;
  X.setIdentity();
  add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), X);
  if (t.type == TerrainType::kStairs) {
    const StairsConfig& s = t.stairs;
    const double landing = 1.5;  // length of the top landing, m
    for (int k = 1; k <= s.count; ++k) {
      const double x0 = s.start_x_m + (k - 1) * s.depth_m;
      const double x1 = s.start_x_m + s.count * s.depth_m + landing;
      const double h = k * s.height_m;
      auto box = std::make_unique<btBoxShape>(btVector3(0.5 * (x1 - x0), 2.0, 0.5 * h));
      box->setMargin(s.edge_radius_m);  // btBoxShape keeps its size: margin rounds the edges
      X.setOrigin(btVector3(0.5 * (x0 + x1), 0.0, 0.5 * h));
      add(std::move(box), X);
    }
  }
}

void Simulation::Impl::BuildBody(const gaits::InitialPose& pose) {
  const BodyModel& b = robot.body;
  const double m_mount = config.physics.hip_mount_mass_kg;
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
  double mass = m_rest;
  btVector3 inertia(I.x(), I.y(), I.z());
  if (config.physics.fixed_body) {
    mass *= 1e6;
    inertia *= 1e6;
  }
  auto shape = std::make_unique<btBoxShape>(
      btVector3(0.5 * b.size_m.x(), 0.5 * b.size_m.y(), 0.5 * b.size_m.z()));
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(0, 0, pose.body_height_m));
  auto mb = std::make_unique<btMultiBody>(0, mass, inertia, false, false);
  mb->finalizeMultiDof();
  mb->setBaseWorldTransform(X);
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  world->addMultiBody(mb.get());
  auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), -1);
  col->setCollisionShape(shape.get());
  col->setWorldTransform(X);
  col->setFriction(1.0);
  col->setRestitution(0.0);
  col->setActivationState(DISABLE_DEACTIVATION);
  col->setUserIndex(-1);
  world->addCollisionObject(col.get(), kGroupBody, kGroupTerrain);
  mb->setBaseCollider(col.get());
  colliders.push_back(std::move(col));
  body = mb.get();
  body_mass_kg = mass;
  multibodies.push_back(std::move(mb));
  shapes.push_back(std::move(shape));
  total_mass_kg = b.mass_kg + kNumLegs * robot.LegMass();
}

void Simulation::Impl::BuildLeg(int leg, const LegAngles& angles) {
  const LinkageGeometry& g = robot.linkage;
  if (!(angles.theta_rad >= robot.theta_min - 1e-9 && angles.theta_rad <= robot.theta_max + 1e-9)) {
    throw std::invalid_argument("initial theta out of range");
  }
  LegParts& lp = legs[leg];
  const LegPoints pts = ComputeLegPoints(g, angles.theta_rad, angles.beta_rad);
  const std::array<BarMass, kNumBars> bars = ComputeBarMasses(robot, angles.theta_rad);
  const Mat2 rot = RotBeta(angles.beta_rad);

  // Link frames: origin at the bar's COM, axes along the principal axes of its in-plane second
  // moment (a rotation about y), all in the hip frame at the initial pose.
  std::array<btTransform, kNumLinks> X_HL;
  std::array<btVector3, kNumLinks> inertia;
  std::array<double, kNumLinks> mass;
  for (int k = 0; k < kNumLinks; ++k) {
    const BarMass& bar = bars[k];  // same order: crank, ADE, DC, upper, lower; R then L
    const Vec2 com = rot * bar.com_H;
    const Mat2 S = rot * bar.second_moment * rot.transpose();
    Eigen::SelfAdjointEigenSolver<Mat2> es(S);
    const Vec2 e1 = es.eigenvectors().col(0);
    const double sxx = es.eigenvalues()(0), szz = es.eigenvalues()(1);
    const bool rim = bar.kind == BarKind::kUpperRim || bar.kind == BarKind::kLowerRim;
    const double lateral = bar.mass_kg * std::pow(rim ? g.rim_width : 0.01, 2) / 12.0;
    // x' = (e1.x, 0, e1.z), y' = y, z' = x' x y'.
    btMatrix3x3 basis(e1.x(), 0.0, -e1.y(), 0.0, 1.0, 0.0, e1.y(), 0.0, e1.x());
    X_HL[k] = btTransform(basis, ToBt(com));
    inertia[k] = btVector3(szz + lateral, sxx + szz, sxx + lateral);
    mass[k] = bar.mass_kg;
  }
  auto local = [&](int link, const Vec2& p_H) { return X_HL[link].inverse() * ToBt(p_H); };

  auto mb = std::make_unique<btMultiBody>(kNumLinks, config.physics.hip_mount_mass_kg,
                                          btVector3(1e-4, 1e-4, 1e-4), false, false);
  const btVector3 axis(0, -1, 0);
  for (int k = 0; k < kNumLinks; ++k) {
    const SidePoints& s = pts.side[k < kCrankL ? 0 : 1];
    const int kind = k % 5;
    const Vec2 pivot = kind == 0   ? Vec2(0, 0)
                       : kind == 1 ? s.A
                       : kind == 2 ? s.D
                       : kind == 3 ? s.B
                                   : s.F;
    const int parent = kParent[k] < 0 ? -1 : kParent[k] + (k < kCrankL ? 0 : 0);
    const btTransform X_HP = parent < 0 ? btTransform::getIdentity() : X_HL[parent];
    const btQuaternion q_this = X_HL[k].getRotation(), q_parent = X_HP.getRotation();
    const btQuaternion rot_parent_to_this = q_this.inverse() * q_parent;
    const btVector3 parent_com_to_pivot_P =
        X_HP.getBasis().transpose() * (ToBt(pivot) - X_HP.getOrigin());
    const btVector3 pivot_to_com_L =
        X_HL[k].getBasis().transpose() * (X_HL[k].getOrigin() - ToBt(pivot));
    mb->setupRevolute(k, mass[k], inertia[k], parent, rot_parent_to_this, axis,
                      parent_com_to_pivot_P, pivot_to_com_L, true);
  }
  mb->finalizeMultiDof();
  mb->setHasSelfCollision(false);
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  mb->setMaxCoordinateVelocity(1000.0);
  const btTransform X_WB = body->getBaseWorldTransform();
  const Eigen::Vector3d& h = robot.p_BoH_B[leg];
  const btTransform X_WH =
      X_WB * btTransform(btQuaternion::getIdentity(), btVector3(h.x(), h.y(), h.z()));
  mb->setBaseWorldTransform(X_WH);
  world->addMultiBody(mb.get());

  // Colliders: rims get their arc shape; every other bar a tiny sphere that collides with nothing
  // (a link without a collider has its constraints silently skipped by Bullet).
  auto tiny = std::make_unique<btSphereShape>(0.001);
  auto make_collider = [&](int link, btCollisionShape* shape, int group, int mask, RimInfo* rim) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), link);
    col->setCollisionShape(shape);
    const btTransform X = link < 0 ? X_WH : X_WH * X_HL[link];
    col->setWorldTransform(X);
    col->setFriction(1.0);  // combined friction = terrain friction x 1
    col->setRestitution(0.0);
    col->setActivationState(DISABLE_DEACTIVATION);
    col->setUserIndex(leg * 16 + link);
    col->setUserPointer(rim);
    world->addCollisionObject(col.get(), group, mask);
    if (link < 0) {
      mb->setBaseCollider(col.get());
      lp.base_collider = col.get();
    } else {
      mb->getLink(link).m_collider = col.get();
      lp.colliders[link] = col.get();
    }
    colliders.push_back(std::move(col));
  };
  make_collider(-1, tiny.get(), kGroupInert, 0, nullptr);
  const double rho_half_width = std::max(0.0, 0.5 * g.rim_width - g.r);
  int rim_slot = 0;
  for (int k = 0; k < kNumLinks; ++k) {
    const int kind = k % 5;
    const bool right = k < kCrankL;
    const SidePoints& s = pts.side[right ? 0 : 1];
    if (kind != 3 && kind != 4) {
      make_collider(k, tiny.get(), kGroupInert, 0, nullptr);
      continue;
    }
    // Upper rim: arc about U from H to F; lower rim: arc about L from F to G.
    const Vec2 c = kind == 3 ? s.U : s.L;
    const Vec2 e0 = kind == 3 ? s.H : s.F;
    const Vec2 e1 = kind == 3 ? s.F : s.G;
    const btVector3 c_L = local(k, c), a_L = local(k, e0), b_L = local(k, e1);
    const double ang_a = std::atan2(a_L.z() - c_L.z(), a_L.x() - c_L.x());
    const double ang_b = std::atan2(b_L.z() - c_L.z(), b_L.x() - c_L.x());
    const double d = std::remainder(ang_b - ang_a, 2.0 * M_PI);
    const bool a_first = d > 0.0;
    const double start = a_first ? ang_a : ang_b;
    auto shape = std::make_unique<ArcShape>(c_L, g.R, start, std::abs(d), rho_half_width, g.r);
    RimInfo& info = lp.rims[rim_slot++];
    info.leg = leg;
    info.link = k;
    info.shape = shape.get();
    info.end_L[0] = a_first ? a_L : b_L;
    info.end_L[1] = a_first ? b_L : a_L;
    info.end_L[0].setY(0.0);
    info.end_L[1].setY(0.0);
    // Caps kept: upper rims at H (free end), lower rims at F, right lower rim at G (the toe).
    const bool keep_a = kind == 3 ? true : true;    // a = H (upper) or F (lower)
    const bool keep_b = kind == 3 ? false : right;  // b = F (upper) or G (lower)
    info.keep_cap[0] = a_first ? keep_a : keep_b;
    info.keep_cap[1] = a_first ? keep_b : keep_a;
    make_collider(k, shape.get(), kGroupRim, kGroupTerrain, &info);
    shapes.push_back(std::move(shape));
  }
  shapes.push_back(std::move(tiny));

  // Loop closures: C on each side (D-C bar to upper rim), E (A-D-E bars), G (lower rims).
  const double imp = config.physics.closure_max_impulse_ns;
  auto closure = [&](int slot, int la, int lb, const Vec2& p_H) {
    auto c = std::make_unique<PlanarPointConstraint>(mb.get(), la, lb, local(la, p_H),
                                                     local(lb, p_H), imp);
    world->addMultiBodyConstraint(c.get());
    lp.closures[slot] = c.get();
    constraints.push_back(std::move(c));
  };
  closure(0, kDcR, kUpperRimR, pts.side[0].C);
  closure(1, kDcL, kUpperRimL, pts.side[1].C);
  closure(2, kAdeR, kAdeL, pts.side[0].E);
  closure(3, kLowerRimR, kLowerRimL, pts.side[0].G);

  // Hip mount welded to the body.
  auto mount = std::make_unique<WeldConstraint>(mb.get(), body, btVector3(0, 0, 0),
                                                btVector3(h.x(), h.y(), h.z()), 1e3);
  world->addMultiBodyConstraint(mount.get());
  lp.mount = mount.get();
  constraints.push_back(std::move(mount));

  // Joint points for kinematic comparison.
  for (int side = 0; side < 2; ++side) {
    const SidePoints& s = pts.side[side];
    const int o = side == 0 ? 0 : kCrankL;
    const std::array<std::pair<int, Vec2>, 10> src = {{{o + kAdeR, s.A},
                                                       {o + kUpperRimR, s.B},
                                                       {o + kDcR, s.C},
                                                       {o + kDcR, s.D},
                                                       {o + kAdeR, s.E},
                                                       {o + kLowerRimR, s.F},
                                                       {o + kLowerRimR, s.G},
                                                       {o + kUpperRimR, s.H},
                                                       {o + kUpperRimR, s.U},
                                                       {o + kLowerRimR, s.L}}};
    for (int i = 0; i < 10; ++i)
      lp.points[side][i] = {src[i].first, local(src[i].first, src[i].second)};
  }
  const MotorAngles m0 = ToMotorAngles(angles, g.theta0);
  // Mechanical stops of the opening: theta_min (wheel mode, the cranks cannot pass each other)
  // and theta_max (full extension). phi_R - phi_L = 2 (theta - theta0); at zero joint angles
  // it is dphi0.
  const double dphi0 = m0.phi_R_rad - m0.phi_L_rad;
  if (config.motor.mechanical_stop) {
    auto lo = std::make_unique<ThetaStopConstraint>(
        mb.get(), kCrankR, kCrankL, 1.0, dphi0 - 2.0 * (robot.theta_min - g.theta0), 10.0);
    world->addMultiBodyConstraint(lo.get());
    lp.stops[0] = lo.get();
    constraints.push_back(std::move(lo));
  }
  auto hi = std::make_unique<ThetaStopConstraint>(mb.get(), kCrankR, kCrankL, -1.0,
                                                  2.0 * (robot.theta_max - g.theta0) - dphi0, 10.0);
  world->addMultiBodyConstraint(hi.get());
  lp.stops[1] = hi.get();
  constraints.push_back(std::move(hi));
  lp.phi0_R = m0.phi_R_rad;
  lp.phi0_L = m0.phi_L_rad;
  target_rad[2 * leg] = m0.phi_R_rad;
  target_rad[2 * leg + 1] = m0.phi_L_rad;
  lp.mb = mb.get();
  multibodies.push_back(std::move(mb));
}

void Simulation::Impl::AdaptIterations(double closure_error_m) {
  const PhysicsConfig& p = config.physics;
  bool on_stop = false;  // a leg resting on a stop: the stop rows need the full count
  bool wheel = false;    // a leg on its theta_min stop (wheel mode)
  for (const LegParts& lp : legs) {
    for (const ThetaStopConstraint* st : lp.stops) on_stop = on_stop || (st && st->Engaged());
    wheel = wheel || (lp.stops[0] && lp.stops[0]->Engaged());
  }
  if (p.warmstart > 0.0) {
    world->getSolverInfo().m_articulatedWarmstartingFactor =
        wheel ? p.wheel_warmstart : p.warmstart;
  }
  // PGS: min_solver_iterations while the closures are good and no leg is on a stop, else the
  // full count for adaptive_hold_steps (wheel mode: wheel_solver_iterations).
  if (on_stop || closure_error_m > p.adaptive_closure_threshold_m) {
    hold_steps_left = p.adaptive_hold_steps;
  } else if (hold_steps_left > 0) {
    --hold_steps_left;
  }
  const bool full = hold_steps_left > 0 || p.min_solver_iterations >= p.solver_iterations;
  // The direct solver: always (solver dantzig), while a leg rests on a stop (stop_solver
  // dantzig), or instead of the full PGS count (solver adaptive). PGS stays its fallback.
  UseDirectSolver(p.solver == SolverKind::kDantzig ||
                  (on_stop && p.stop_solver == SolverKind::kDantzig) ||
                  (full && p.solver == SolverKind::kAdaptive));
  world->getSolverInfo().m_numIterations = wheel && p.wheel_solver_iterations > 0
                                               ? p.wheel_solver_iterations
                                           : full ? p.solver_iterations
                                                  : p.min_solver_iterations;
}

// Switches between the PGS solver and the direct Dantzig MLCP solver (exact impulses of every
// row of the island; the closures then hold to rounding). Dantzig needs a small CFM: with the
// linkage on its stop and two rims touching at a junction the rows are nearly dependent
// (without it Dantzig returns inaccurate impulses and the rolling force ripple is 50-90 %).
void Simulation::Impl::UseDirectSolver(bool direct) {
  if (direct == using_mlcp) return;
  using_mlcp = direct;
  btContactSolverInfo& info = world->getSolverInfo();
  if (direct) {
    world->setMultiBodyConstraintSolver(mlcp_solver.get());
    info.m_globalCfm = config.physics.dantzig_cfm;
  } else {
    world->setMultiBodyConstraintSolver(solver.get());
    info.m_globalCfm = 0.0;
  }
}

void Simulation::Impl::ReadMotor(int leg, int k, double* phi, double* phidot) const {
  const LegParts& lp = legs[leg];
  const int link = k == 0 ? kCrankR : kCrankL;
  *phi = (k == 0 ? lp.phi0_R : lp.phi0_L) + lp.mb->getJointPos(link);
  *phidot = lp.mb->getJointVel(link);
}

LegAngles Simulation::Impl::TrueAngles(int leg) const {
  double pr, pl, v;
  ReadMotor(leg, 0, &pr, &v);
  ReadMotor(leg, 1, &pl, &v);
  return ToLegAngles({pr, pl}, robot.linkage.theta0);
}

void Simulation::Impl::ApplyMotorTorques() {
  const MotorConfig& mc = config.motor;
  const double limit = robot.motor.torque_limit_nm;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < 2; ++k) {
      const int m = 2 * leg + k;
      double tau = 0.0;
      if (motors_enabled) {
        double phi, phidot;
        ReadMotor(leg, k, &phi, &phidot);
        const double e = target_rad[m] - phi;
        if (mc.ki > 0.0) {
          integral[m] += e * dt;
          const double cap = mc.integral_limit_nm / mc.ki;
          integral[m] = std::clamp(integral[m], -cap, cap);
        }
        tau = std::clamp(mc.kp * e + mc.ki * integral[m] - mc.kd * phidot, -limit, limit);
      }
      applied_nm[m] = tau;
      legs[leg].mb->addJointTorque(k == 0 ? kCrankR : kCrankL, tau);
    }
  }
}

void Simulation::Impl::FillSensors(SensorSample* s) {
  const NoiseConfig& n = config.noise;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int k = 0; k < 2; ++k) {
      double phi, phidot;
      ReadMotor(leg, k, &phi, &phidot);
      s->motor_angle_rad[2 * leg + k] = phi + Noise(n.encoder_sigma);
      s->motor_torque_nm[2 * leg + k] = applied_nm[2 * leg + k] + Noise(n.torque_sigma);
    }
  }
  const btTransform X_WB = body->getBaseWorldTransform();
  const btMatrix3x3& R_WB = X_WB.getBasis();
  const btVector3 w_B = R_WB.transpose() * body->getBaseOmega();
  const btVector3 v_W = body->getBaseVel();
  const btVector3 a_W = (v_W - v_prev_W) / config.physics.ControlDt();
  const btVector3 f_B = R_WB.transpose() * (a_W - world->getGravity());
  for (int i = 0; i < 3; ++i) {
    s->gyro_B[i] = w_B[i] + Noise(n.gyro_sigma);
    s->accel_B[i] = f_B[i] + Noise(n.accel_sigma);
  }
  // Attitude: true attitude turned by a small random rotation in {B}.
  const btVector3 dth(Noise(n.attitude_sigma), Noise(n.attitude_sigma), Noise(n.attitude_sigma));
  const double ang = dth.length();
  btQuaternion q = X_WB.getRotation();
  if (ang > 0.0) q = q * btQuaternion(dth / ang, ang);
  q.normalize();
  s->q_WB = {q.w(), q.x(), q.y(), q.z()};
}

void Simulation::Impl::FillTruth(GroundTruth* t) const {
  const btTransform X_WB = body->getBaseWorldTransform();
  const btQuaternion q = X_WB.getRotation();
  const btVector3 v = body->getBaseVel();
  const btVector3 w_B = X_WB.getBasis().transpose() * body->getBaseOmega();
  for (int i = 0; i < 3; ++i) {
    t->p_WB[i] = X_WB.getOrigin()[i];
    t->v_WB_W[i] = v[i];
    t->w_WB_B[i] = w_B[i];
  }
  t->q_WB = {q.w(), q.x(), q.y(), q.z()};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles a = TrueAngles(leg);
    t->theta_rad[leg] = a.theta_rad;
    t->beta_rad[leg] = a.beta_rad;
    t->legs[leg] = LegTruth{};
  }
  // Contact forces: every point of every rim-terrain manifold (impulse / dt).
  std::array<btVector3, kNumLegs> f_W, p_sum_W, p_max_W;
  std::array<double, kNumLegs> fn_sum{}, fn_max{};
  for (int i = 0; i < kNumLegs; ++i) f_W[i] = p_sum_W[i] = p_max_W[i] = btVector3(0, 0, 0);
  btDispatcher* d = world->getDispatcher();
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
      f_W[rim->leg] += f;
      p_sum_W[rim->leg] += fn * p;
      fn_sum[rim->leg] += fn;
      t->legs[rim->leg].num_points += 1;
      if (fn > fn_max[rim->leg]) {
        fn_max[rim->leg] = fn;
        p_max_W[rim->leg] = p;
      }
    }
  }
  // The segment and alpha come from the centre of pressure when all points form one patch
  // (within kPatch of it: e.g. two rims sharing the contact at a junction in wheel mode), else
  // from the strongest point (separate contacts, the centre would lie between them).
  constexpr double kPatch = 0.005;  // m
  std::array<bool, kNumLegs> one_patch;
  one_patch.fill(true);
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    bool r0 = false;
    const RimInfo* rim = TerrainRim(man, &r0);
    if (!rim || fn_sum[rim->leg] <= 0.0) continue;
    const btVector3 cop = p_sum_W[rim->leg] / fn_sum[rim->leg];
    for (int i = 0; i < man->getNumContacts(); ++i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      if (pt.m_appliedImpulse <= 0.0) continue;
      const btVector3 p = r0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
      if ((p - cop).length2() > kPatch * kPatch) one_patch[rim->leg] = false;
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegTruth& lt = t->legs[leg];
    lt.normal_force_n = fn_sum[leg];
    lt.contact = fn_sum[leg] > config.truth.contact_threshold_n;
    for (int i = 0; i < 3; ++i) lt.f_contact_W[i] = f_W[leg][i];
    if (fn_sum[leg] <= 0.0) continue;
    const btVector3 p = p_sum_W[leg] / fn_sum[leg];
    for (int i = 0; i < 3; ++i) lt.p_contact_W[i] = p[i];
    const btTransform X_WH = legs[leg].mb->getBaseWorldTransform();
    const btVector3 p_H = X_WH.inverse() * p;
    lt.p_contact_H = {p_H.x(), p_H.z()};
    const btVector3 pm_H = X_WH.inverse() * (one_patch[leg] ? p : p_max_W[leg]);
    const double theta = std::clamp(t->theta_rad[leg], robot.linkage.theta0, robot.theta_max + 0.1);
    const RimGeometry geom = ComputeRimGeometry(robot.linkage, theta);
    const RimProjection pr = ProjectOntoRim(geom, t->beta_rad[leg], Vec2(pm_H.x(), pm_H.z()));
    lt.segment = pr.segment;
    lt.alpha_rad = pr.alpha_rad;
  }
}

Simulation::Simulation(const RobotDescription& robot, const SimConfig& config,
                       const gaits::InitialPose& pose)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.robot = robot;
  s.config = config;
  s.motors_enabled = config.motor.enabled;
  s.dt = config.physics.PhysicsDt();
  s.rng.seed(config.noise.seed);
  s.BuildWorld();
  s.BuildTerrain();
  s.BuildBody(pose);
  for (int leg = 0; leg < kNumLegs; ++leg) s.BuildLeg(leg, pose.legs[leg]);
  for (auto& mb : s.multibodies) {
    btAlignedObjectArray<btQuaternion> q;
    btAlignedObjectArray<btVector3> v;
    mb->updateCollisionObjectWorldTransforms(q, v);
  }
  s.closure_error_m = s.ComputeClosureErrorM();
}

Simulation::~Simulation() {
  if (!impl_ || !impl_->world) return;
  Impl& s = *impl_;
  for (auto& c : s.constraints) s.world->removeMultiBodyConstraint(c.get());
  for (auto& c : s.colliders) s.world->removeCollisionObject(c.get());
  for (auto& mb : s.multibodies) s.world->removeMultiBody(mb.get());
  for (auto& o : s.objects) s.world->removeCollisionObject(o.get());
}

void Simulation::Step(const MotorCommand& command, SensorSample* sensors, GroundTruth* truth) {
  Impl& s = *impl_;
  const LinkageGeometry& g = s.robot.linkage;
  // Targets, with theta held just above the mechanical stop (wheel mode) and below the max.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegAngles a = ToLegAngles(
        {command.motor_angle_rad[2 * leg], command.motor_angle_rad[2 * leg + 1]}, g.theta0);
    a.theta_rad = std::clamp(a.theta_rad, s.robot.theta_min + s.config.motor.theta_stop_margin_rad,
                             s.robot.theta_max);
    // Wheel mode against the hard stop: the motors press the cranks together with a preload
    // (the PID target lies below the stop), so the opening loads of rolling cannot lift the
    // linkage off it and the four rims stay on one circle.
    if (s.config.motor.mechanical_stop && a.theta_rad <= s.robot.theta_min + 1e-9) {
      a.theta_rad = s.robot.theta_min - s.config.motor.theta_stop_preload_rad;
    }
    const MotorAngles m = ToMotorAngles(a, g.theta0);
    s.target_rad[2 * leg] = m.phi_R_rad;
    s.target_rad[2 * leg + 1] = m.phi_L_rad;
  }
  s.v_prev_W = s.body->getBaseVel();
  for (int k = 0; k < s.config.physics.substeps; ++k) {
    s.ApplyMotorTorques();
    if (s.config.physics.fixed_body) s.body->addBaseForce(-s.body_mass_kg * s.world->getGravity());
    s.world->stepSimulation(s.dt, 0, s.dt);
    s.time_s += s.dt;
    s.closure_error_m = s.ComputeClosureErrorM();
    s.AdaptIterations(s.closure_error_m);
  }
  if (sensors) {
    s.FillSensors(sensors);
    sensors->stamp_s = s.time_s;
  }
  if (truth) {
    s.FillTruth(truth);
    truth->stamp_s = s.time_s;
  }
}

double Simulation::TimeS() const { return impl_->time_s; }

double Simulation::ClosureErrorM() const { return impl_->closure_error_m; }

double Simulation::Impl::ComputeClosureErrorM() const {
  double e = 0.0;
  for (const LegParts& lp : legs) {
    for (const PlanarPointConstraint* c : lp.closures) e = std::max(e, c->ErrorM());
  }
  return e;
}

LegPoints Simulation::SimulatedLegPointsH(int leg) const {
  const LegParts& lp = impl_->legs.at(leg);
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

double Simulation::LegEnergyJ(int leg) const {
  const LegParts& lp = impl_->legs.at(leg);
  const btMultiBody* mb = lp.mb;
  btVector3 omega[kNumLinks + 1], vel[kNumLinks + 1];
  mb->compTreeLinkVelocities(omega, vel);
  const double g = impl_->robot.gravity_mps2;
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

void Simulation::SetMotorsEnabled(bool enabled) { impl_->motors_enabled = enabled; }
double Simulation::TotalMassKg() const { return impl_->total_mass_kg; }
double Simulation::TotalWeightN() const { return impl_->total_mass_kg * impl_->robot.gravity_mps2; }
const RobotDescription& Simulation::robot() const { return impl_->robot; }
const SimConfig& Simulation::config() const { return impl_->config; }

SimRunner::SimRunner(const RobotDescription& robot, const SimConfig& config,
                     std::unique_ptr<gaits::CommandSource> source)
    : source_(std::move(source)) {
  if (!source_) throw std::invalid_argument("SimRunner needs a command source");
  sim_ = std::make_unique<Simulation>(robot, config, source_->Initial());
  // Latest sample before the first tick: the spawn pose, noise-free.
  const gaits::InitialPose pose = source_->Initial();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const MotorAngles m = ToMotorAngles(pose.legs[leg], robot.linkage.theta0);
    out_.sensors.motor_angle_rad[2 * leg] = m.phi_R_rad;
    out_.sensors.motor_angle_rad[2 * leg + 1] = m.phi_L_rad;
  }
}

const TickOutput& SimRunner::Tick() {
  const double t = sim_->TimeS();
  out_.command.seq = seq_;
  out_.command.stamp_s = t;
  source_->Command(t, out_.sensors, &out_.command);
  sim_->Step(out_.command, &out_.sensors, &out_.truth);
  out_.sensors.seq = seq_;
  out_.truth.seq = seq_;
  ++seq_;
  max_closure_error_m_ = std::max(max_closure_error_m_, sim_->ClosureErrorM());
  return out_;
}

}  // namespace legwheel::sim
