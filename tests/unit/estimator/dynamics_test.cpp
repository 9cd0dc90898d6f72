// Simplified model: M SPD, dT/dq and g against finite differences, Mdot - 2C skew-symmetric.
#include "legwheel/estimator/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "model_sim.hpp"
#include "test_common.hpp"

namespace legwheel {
namespace {

VecQ RandomQ(std::mt19937& rng, const DynamicsModel& m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  VecQ q;
  q[kIdxX] = u(rng);
  q[kIdxZ] = u(rng);
  q[kIdxRoll] = 0.5 * u(rng);
  q[kIdxPitch] = 0.5 * u(rng);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[ThetaIndex(leg)] = m.theta_min + (m.theta_max - m.theta_min) * 0.5 * (1.0 + u(rng));
    q[BetaIndex(leg)] = 3.0 * u(rng);
  }
  return q;
}
VecQ RandomQd(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  VecQ v;
  for (int i = 0; i < kNumDof; ++i) v[i] = u(rng);
  return v;
}

class DynamicsTest : public ::testing::Test {
 protected:
  RobotDescription robot = test::TestRobot();
  DynamicsModel model = MakeDynamicsModel(robot);
};

TEST_F(DynamicsTest, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (int i = 0; i < 500; ++i) {
    const VecQ q = RandomQ(rng, model);
    MatQ M;
    ComputeMassMatrix(model, q, &M);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    Eigen::SelfAdjointEigenSolver<MatQ> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-6) << "at sample " << i;
    // 1/2 qd^T M qd equals the kinetic energy computed from the velocities directly.
    const VecQ qd = RandomQd(rng);
    EXPECT_NEAR(0.5 * qd.dot(M * qd), KineticEnergy(model, q, qd), 1e-9);
  }
}

TEST_F(DynamicsTest, TotalMassAndTranslationBlock) {
  const VecQ q = test::NominalPose();
  MatQ M;
  ComputeMassMatrix(model, q, &M);
  EXPECT_NEAR(M(kIdxX, kIdxX), robot.TotalMass(), 1e-12);
  EXPECT_NEAR(M(kIdxZ, kIdxZ), robot.TotalMass(), 1e-12);
  EXPECT_NEAR(M(kIdxX, kIdxZ), 0.0, 1e-12);
}

TEST_F(DynamicsTest, KineticEnergyGradientMatchesFiniteDifference) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100; ++i) {
    const VecQ q = RandomQ(rng, model), qd = RandomQd(rng);
    VecQ dT;
    KineticEnergyGradient(model, q, qd, &dT);
    for (int k = 0; k < kNumDof; ++k) {
      const double h = 1e-6;
      VecQ qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (KineticEnergy(model, qp, qd) - KineticEnergy(model, qm, qd)) / (2 * h);
      EXPECT_NEAR(dT[k], fd, 1e-6 * (1.0 + std::abs(fd))) << "k=" << k;
    }
  }
}

TEST_F(DynamicsTest, GravityMatchesFiniteDifference) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const VecQ q = RandomQ(rng, model);
    VecQ g;
    GravityVector(model, q, &g);
    for (int k = 0; k < kNumDof; ++k) {
      const double h = 1e-6;
      VecQ qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (PotentialEnergy(model, qp) - PotentialEnergy(model, qm)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-5 * (1.0 + std::abs(fd))) << "k=" << k;
    }
  }
}

TEST_F(DynamicsTest, ChristoffelCoriolisSkewAndIdentity) {
  std::mt19937 rng(4);
  for (int i = 0; i < 30; ++i) {
    const VecQ q = RandomQ(rng, model), qd = RandomQd(rng);
    MatQ C, Md;
    CoriolisMatrix(model, q, qd, &C);
    MassMatrixRate(model, q, qd, &Md);
    const MatQ N = Md - 2.0 * C;
    EXPECT_LT((N + N.transpose()).norm(), 1e-9 * (1.0 + Md.norm()));
    // Mdot by finite difference along qd.
    MatQ Mp, Mm;
    const double h = 1e-6;
    ComputeMassMatrix(model, q + h * qd, &Mp);
    ComputeMassMatrix(model, q - h * qd, &Mm);
    EXPECT_LT((Md - (Mp - Mm) / (2 * h)).norm(), 1e-5 * (1.0 + Md.norm()));
    // C^T qd = dT/dq (the identity the observer relies on).
    VecQ dT;
    KineticEnergyGradient(model, q, qd, &dT);
    EXPECT_LT((C.transpose() * qd - dT).norm(), 1e-9 * (1.0 + dT.norm()));
  }
}

TEST_F(DynamicsTest, EnergyConservedWithoutForces) {
  // Free flight without gravity effects on the energy balance: T + V constant (RK4, 0.2 s).
  std::mt19937 rng(5);
  VecQ q = test::NominalPose(), qd = 0.5 * RandomQd(rng);
  auto energy = [&](const VecQ& a, const VecQ& b) {
    return KineticEnergy(model, a, b) + PotentialEnergy(model, a);
  };
  auto acc = [&](const VecQ& a, const VecQ& b) {
    MatQ M, Md;
    VecQ dT, g;
    ComputeMassMatrix(model, a, &M);
    MassMatrixRate(model, a, b, &Md);
    KineticEnergyGradient(model, a, b, &dT);
    GravityVector(model, a, &g);
    return VecQ(M.ldlt().solve(dT - Md * b - g));
  };
  const double E0 = energy(q, qd), h = 1e-4;
  for (int k = 0; k < 2000; ++k) {
    const VecQ k1v = acc(q, qd), k1q = qd;
    const VecQ k2v = acc(q + 0.5 * h * k1q, qd + 0.5 * h * k1v), k2q = qd + 0.5 * h * k1v;
    const VecQ k3v = acc(q + 0.5 * h * k2q, qd + 0.5 * h * k2v), k3q = qd + 0.5 * h * k2v;
    const VecQ k4v = acc(q + h * k3q, qd + h * k3v), k4q = qd + h * k3v;
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  EXPECT_NEAR(energy(q, qd), E0, 1e-6 * std::abs(E0) + 1e-6);
}

}  // namespace
}  // namespace legwheel
