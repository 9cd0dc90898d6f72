// Builds one leg in the Bullet world (BuildLeg of robot_builder.hpp), in stages, in this order
// (the order of the Bullet calls fixes the simulation bit for bit): link frames, the multibody
// tree, colliders, loop closures, the hip weld, the joint points, the theta stops.
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "legwheel/mass_properties.hpp"
#include "robot_builder.hpp"
#include "weld_constraint.hpp"

namespace legwheel::sim {
namespace {

btVector3 ToBt(const Vec2& p_xz) { return btVector3(p_xz.x(), 0.0, p_xz.y()); }

// Per link: its frame in the hip frame at the initial pose (origin at the bar's COM, axes along
// the principal axes of its in-plane second moment, a rotation about y), principal moments of
// inertia, kg m^2, and mass, kg.
struct LinkFrames {
  std::array<btTransform, kNumLinks> X_HL;
  std::array<btVector3, kNumLinks> inertia;
  std::array<double, kNumLinks> mass;
  /// A point p_H of the hip frame in the frame of `link`.
  btVector3 Local(int link, const Vec2& p_H) const { return X_HL[link].inverse() * ToBt(p_H); }
};

LinkFrames ComputeLinkFrames(const RobotDescription& robot, const LegAngles& angles) {
  const LinkageGeometry& g = robot.linkage;
  const std::array<BarMass, kNumBars> bars = ComputeBarMasses(robot, angles.theta_rad);
  const Mat2 rot = RotBeta(angles.beta_rad);
  LinkFrames f;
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
    f.X_HL[k] = btTransform(basis, ToBt(com));
    f.inertia[k] = btVector3(szz + lateral, sxx + szz, sxx + lateral);
    f.mass[k] = bar.mass_kg;
  }
  return f;
}

// The leg's tree: a hip-mount base and ten revolute bars about (0, -1, 0) (a positive joint
// angle is a positive complex angle), each pinned to its parent at its pivot.
std::unique_ptr<btMultiBody> MakeLegTree(const LinkFrames& f, const LegPoints& pts,
                                         double hip_mount_mass_kg) {
  auto mb = std::make_unique<btMultiBody>(kNumLinks, hip_mount_mass_kg, btVector3(1e-4, 1e-4, 1e-4),
                                          false, false);
  const btVector3 axis(0, -1, 0);
  for (int k = 0; k < kNumLinks; ++k) {
    const SidePoints& s = pts.side[IsRight(k) ? 0 : 1];
    const LinkId bar = BarOf(k);
    const Vec2 pivot = bar == kCrankR      ? Vec2(0, 0)
                       : bar == kAdeR      ? s.A
                       : bar == kDcR       ? s.D
                       : bar == kUpperRimR ? s.B
                                           : s.F;
    const int parent = kParent[k];
    const btTransform X_HP = parent < 0 ? btTransform::getIdentity() : f.X_HL[parent];
    const btQuaternion q_this = f.X_HL[k].getRotation(), q_parent = X_HP.getRotation();
    const btQuaternion rot_parent_to_this = q_this.inverse() * q_parent;
    const btVector3 parent_com_to_pivot_P =
        X_HP.getBasis().transpose() * (ToBt(pivot) - X_HP.getOrigin());
    const btVector3 pivot_to_com_L =
        f.X_HL[k].getBasis().transpose() * (f.X_HL[k].getOrigin() - ToBt(pivot));
    mb->setupRevolute(k, f.mass[k], f.inertia[k], parent, rot_parent_to_this, axis,
                      parent_com_to_pivot_P, pivot_to_com_L, true);
  }
  mb->finalizeMultiDof();
  mb->setHasSelfCollision(false);
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setCanSleep(false);
  mb->setUseGyroTerm(true);
  mb->setMaxCoordinateVelocity(1000.0);
  return mb;
}

class LegBuilder {
 public:
  LegBuilder(const RobotDescription& robot, const SimConfig& config, int leg,
             const LegAngles& angles, BulletWorld* world, RobotParts* parts)
      : robot_(robot),
        config_(config),
        leg_(leg),
        angles_(angles),
        w_(world),
        body_(parts->body),
        lp_(parts->legs[leg]),
        pts_(ComputeLegPoints(robot.linkage, angles.theta_rad, angles.beta_rad)),
        h_(robot.p_BoH_B[leg].x(), robot.p_BoH_B[leg].y(), robot.p_BoH_B[leg].z()) {}

  void Build() {
    frames_ = ComputeLinkFrames(robot_, angles_);
    AddTree();
    AddColliders();
    // Loop closures: C on each side (D-C bar to upper rim), E (A-D-E bars), G (lower rims).
    AddClosure(0, kDcR, kUpperRimR, pts_.side[0].C);
    AddClosure(1, kDcL, kUpperRimL, pts_.side[1].C);
    AddClosure(2, kAdeR, kAdeL, pts_.side[0].E);
    AddClosure(3, kLowerRimR, kLowerRimL, pts_.side[0].G);
    WeldHipMount();
    RecordJointPoints();
    AddThetaStops();
    lp_.mb = mb_.get();
    w_->multibodies.push_back(std::move(mb_));
  }

 private:
  void AddTree() {
    mb_ = MakeLegTree(frames_, pts_, config_.physics.hip_mount_mass_kg);
    const btTransform X_WB = body_->getBaseWorldTransform();
    X_WH_ = X_WB * btTransform(btQuaternion::getIdentity(), h_);
    mb_->setBaseWorldTransform(X_WH_);
    w_->world->addMultiBody(mb_.get());
  }

  // Rims get their arc shape; every other bar a tiny sphere that collides with nothing (a link
  // without a collider has its constraints silently skipped by Bullet).
  void AddColliders() {
    auto tiny = std::make_unique<btSphereShape>(0.001);
    AddCollider(-1, tiny.get(), kGroupInert, 0, nullptr);
    int rim_slot = 0;
    for (int k = 0; k < kNumLinks; ++k) {
      const LinkId bar = BarOf(k);
      if (bar != kUpperRimR && bar != kLowerRimR) {
        AddCollider(k, tiny.get(), kGroupInert, 0, nullptr);
        continue;
      }
      AddRim(k, &lp_.rims[rim_slot++]);
    }
    w_->shapes.push_back(std::move(tiny));
  }

  // link -1: the base (hip mount).
  void AddCollider(int link, btCollisionShape* shape, int group, int mask, RimInfo* rim) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), link);
    col->setCollisionShape(shape);
    const btTransform X = link < 0 ? X_WH_ : X_WH_ * frames_.X_HL[link];
    col->setWorldTransform(X);
    col->setFriction(1.0);  // combined friction = terrain friction x 1
    col->setRestitution(0.0);
    col->setActivationState(DISABLE_DEACTIVATION);
    col->setUserIndex(leg_ * 16 + link);
    col->setUserPointer(rim);
    w_->world->addCollisionObject(col.get(), group, mask);
    if (link < 0) {
      mb_->setBaseCollider(col.get());
      lp_.base_collider = col.get();
    } else {
      mb_->getLink(link).m_collider = col.get();
      lp_.colliders[link] = col.get();
    }
    w_->colliders.push_back(std::move(col));
  }

  // Upper rim: arc about U from H to F; lower rim: arc about L from F to G.
  void AddRim(int k, RimInfo* info) {
    const LinkageGeometry& g = robot_.linkage;
    const double rho_half_width = std::max(0.0, 0.5 * g.rim_width - g.r);
    const bool upper = BarOf(k) == kUpperRimR;
    const bool right = IsRight(k);
    const SidePoints& s = pts_.side[right ? 0 : 1];
    const Vec2 c = upper ? s.U : s.L;
    const Vec2 e0 = upper ? s.H : s.F;
    const Vec2 e1 = upper ? s.F : s.G;
    const btVector3 c_L = frames_.Local(k, c), a_L = frames_.Local(k, e0);
    const btVector3 b_L = frames_.Local(k, e1);
    const double ang_a = std::atan2(a_L.z() - c_L.z(), a_L.x() - c_L.x());
    const double ang_b = std::atan2(b_L.z() - c_L.z(), b_L.x() - c_L.x());
    const double d = std::remainder(ang_b - ang_a, 2.0 * M_PI);
    const bool a_first = d > 0.0;
    const double start = a_first ? ang_a : ang_b;
    auto shape = std::make_unique<ArcShape>(c_L, g.R, start, std::abs(d), rho_half_width, g.r);
    info->leg = leg_;
    info->link = k;
    info->shape = shape.get();
    info->end_L[0] = a_first ? a_L : b_L;
    info->end_L[1] = a_first ? b_L : a_L;
    info->end_L[0].setY(0.0);
    info->end_L[1].setY(0.0);
    // Caps kept: upper rims at H (free end), lower rims at F, right lower rim at G (the toe).
    constexpr bool keep_a = true;         // a = H (upper) or F (lower)
    const bool keep_b = !upper && right;  // b = F (upper) or G (lower)
    info->keep_cap[0] = a_first ? keep_a : keep_b;
    info->keep_cap[1] = a_first ? keep_b : keep_a;
    AddCollider(k, shape.get(), kGroupRim, kGroupTerrain, info);
    w_->shapes.push_back(std::move(shape));
  }

  // The pins of links la and lb at the hip-frame point p_H coincide (in the linkage plane).
  void AddClosure(int slot, int la, int lb, const Vec2& p_H) {
    auto c = std::make_unique<PlanarPointConstraint>(mb_.get(), la, lb, frames_.Local(la, p_H),
                                                     frames_.Local(lb, p_H),
                                                     config_.physics.closure_max_impulse_ns);
    w_->world->addMultiBodyConstraint(c.get());
    lp_.closures[slot] = c.get();
    w_->constraints.push_back(std::move(c));
  }

  void WeldHipMount() {
    auto mount = std::make_unique<WeldConstraint>(mb_.get(), body_, btVector3(0, 0, 0), h_, 1e3);
    w_->world->addMultiBodyConstraint(mount.get());
    lp_.mount = mount.get();
    w_->constraints.push_back(std::move(mount));
  }

  // Joint points (link, local position) for the kinematic comparison.
  void RecordJointPoints() {
    for (int side = 0; side < 2; ++side) {
      const SidePoints& s = pts_.side[side];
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
      for (int i = 0; i < 10; ++i) {
        lp_.points[side][i] = {src[i].first, frames_.Local(src[i].first, src[i].second)};
      }
    }
  }

  // Mechanical stops of the opening: theta_min (wheel mode, the cranks cannot pass each other)
  // and theta_max (full extension). phi_R - phi_L = 2 (theta - theta0); at zero joint angles
  // it is dphi0.
  void AddThetaStops() {
    const double theta0 = robot_.linkage.theta0;
    const MotorAngles m0 = ToMotorAngles(angles_, theta0);
    const double dphi0 = m0.phi_R_rad - m0.phi_L_rad;
    if (config_.motor.mechanical_stop) {
      AddStop(0, 1.0, dphi0 - 2.0 * (robot_.theta_min - theta0));
    }
    AddStop(1, -1.0, 2.0 * (robot_.theta_max - theta0) - dphi0);
    lp_.phi0_R = m0.phi_R_rad;
    lp_.phi0_L = m0.phi_L_rad;
  }

  void AddStop(int slot, double sign, double gap_offset) {
    auto stop =
        std::make_unique<ThetaStopConstraint>(mb_.get(), kCrankR, kCrankL, sign, gap_offset, 10.0);
    w_->world->addMultiBodyConstraint(stop.get());
    lp_.stops[slot] = stop.get();
    w_->constraints.push_back(std::move(stop));
  }

  const RobotDescription& robot_;
  const SimConfig& config_;
  const int leg_;
  const LegAngles angles_;
  BulletWorld* w_;
  btMultiBody* body_;
  LegParts& lp_;
  const LegPoints pts_;  // joint points at the initial pose, hip frame
  const btVector3 h_;    // hip point in the body frame, m
  LinkFrames frames_;
  std::unique_ptr<btMultiBody> mb_;
  btTransform X_WH_;  // hip frame at the initial pose
};

}  // namespace

void BuildLeg(const RobotDescription& robot, const SimConfig& config, int leg,
              const LegAngles& angles, BulletWorld* world, RobotParts* parts) {
  if (!(angles.theta_rad >= robot.theta_min - 1e-9 && angles.theta_rad <= robot.theta_max + 1e-9)) {
    throw std::invalid_argument("initial theta out of range");
  }
  LegBuilder(robot, config, leg, angles, world, parts).Build();
}

}  // namespace legwheel::sim
