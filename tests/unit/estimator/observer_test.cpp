// Momentum observer on a simulation of the simplified model itself (RK4 at 0.1 ms, sampled at
// 1 kHz), with a known external force at a known rim point.
#include "legwheel/estimator/observer.hpp"

#include <gtest/gtest.h>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "model_sim.hpp"
#include "test_common.hpp"

namespace legwheel {
namespace {

class ObserverTest : public ::testing::Test {
 protected:
  RobotDescription robot = test::TestRobot();
  DynamicsModel model = MakeDynamicsModel(robot);
  EstimatorConfig config = test::TestConfig();
  double lambda = 2 * M_PI * config.observer.cutoff_hz;
  double dt = config.sample_period_s;
  VecQ q_nominal = test::NominalPose();

  // Swinging legs: a PD hold of the nominal pose plus sinusoids; with `compensate`, the leg
  // rows of the external force are cancelled by the motors (the leg stays put under it).
  test::TorqueFn Torques(const test::ModelSim* sim, const test::ExternalForce* ext, bool compensate,
                         double swing) const {
    return [=](double t, const VecQ& q, const VecQ& qd) {
      VecQ tau = VecQ::Zero();
      for (int leg = 0; leg < kNumLegs; ++leg) {
        for (int j : {ThetaIndex(leg), BetaIndex(leg)})
          tau[j] = 20.0 * (q_nominal[j] - q[j]) - 0.5 * qd[j];
        tau[ThetaIndex(leg)] += swing * std::sin(2 * M_PI * 3.0 * t + leg);
        tau[BetaIndex(leg)] += swing * std::cos(2 * M_PI * 2.0 * t + 0.5 * leg);
      }
      if (compensate && ext) {
        const VecQ te = sim->ExternalGeneralized(q, *ext);
        tau.tail<8>() -= te.tail<8>();
      }
      return tau;
    };
  }

  // Observer core on exact states (accelerometer formulation). Returns, over t >= 5/lambda,
  // the max |tau_hat - tau_ext| and max |tau_hat - LPF(tau_ext)| (LPF: the observer's ideal
  // first-order response), and max |tau_ext|.
  void RunCore(const test::ExternalForce* ext, bool compensate, double swing, double t_end,
               double* err, double* err_lpf, double* fmax) {
    test::ModelSim sim(robot, model);
    sim.q = q_nominal;
    const test::TorqueFn torques = Torques(&sim, ext, compensate, swing);
    MomentumObserver obs(lambda, dt);
    const double gamma = std::exp(-lambda * dt);
    VecQ lpf = VecQ::Zero();
    *err = *err_lpf = *fmax = 0.0;
    const int n = static_cast<int>(t_end / dt);
    for (int k = 0; k <= n; ++k) {
      const double t = k * dt;
      const VecQ tau = torques(t, sim.q, sim.qd);
      const VecQ te = ext ? sim.ExternalGeneralized(sim.q, *ext) : VecQ::Zero().eval();
      const VecQ qdd = sim.Acceleration(sim.q, sim.qd, tau, te);
      VecQ qd_r = sim.qd;
      qd_r[kIdxX] = qd_r[kIdxZ] = 0.0;  // no base linear velocity anywhere
      MatQ M;
      VecQ dT, g;
      ComputeMassMatrix(model, sim.q, &M);
      KineticEnergyGradient(model, sim.q, qd_r, &dT);
      GravityVector(model, sim.q, &g);
      const VecQ p = M * qd_r;
      // Accelerometer: a = f - g e_z with f the specific force; here a = qdd_t.
      const VecQ h = dT - g + tau - M.col(kIdxX) * qdd[kIdxX] - M.col(kIdxZ) * qdd[kIdxZ];
      const VecQ& th = obs.Update(p, h);
      if (k > 0) lpf = gamma * lpf + (1.0 - gamma) * te;
      if (t >= 5.0 / lambda) {
        *err = std::max(*err, (th - te).norm());
        *err_lpf = std::max(*err_lpf, (th - lpf).norm());
        *fmax = std::max(*fmax, te.norm());
      }
      sim.Advance(t, dt, 10, torques, ext);
    }
  }
};

TEST_F(ObserverTest, StepForceWithinOnePercentAfterFiveTimeConstants) {
  // A force on RF's lower rim, applied from t = 0 (the observer starts at zero), aimed at the
  // body COM and with the leg rows held by the motors, so the generalized force stays constant.
  test::ExternalForce ext;
  ext.leg = kRF;
  ext.segment = RimSegment::kLowerL;
  ext.alpha_rad = 0.3;
  const RimPoint rp = ComputeRimPoint(robot.linkage, ext.segment, ext.alpha_rad,
                                      q_nominal[ThetaIndex(kRF)], q_nominal[BetaIndex(kRF)]);
  const Eigen::Vector3d r = -LegPointPositionW(model, q_nominal, kRF, rp.p_H) +
                            Eigen::Vector3d(q_nominal[kIdxX], 0, q_nominal[kIdxZ]);
  ext.f_W = 60.0 * Eigen::Vector3d(r.x(), 0.0, r.z()).normalized();
  double err = 0, err_lpf = 0, fmax = 0;
  RunCore(&ext, true, 0.0, 5.0 / lambda + 0.01, &err, &err_lpf, &fmax);
  EXPECT_GT(fmax, 30.0);
  EXPECT_LT(err, 0.01 * fmax) << "error " << err << " of " << fmax;
}

TEST_F(ObserverTest, TracksVaryingForceOnSwingingLegs) {
  // Force on LH's upper rim while every leg swings: tau_hat equals the first-order low-pass
  // of the applied generalized force (the observer's design response) within 1 %.
  test::ExternalForce ext;
  ext.leg = kLH;
  ext.segment = RimSegment::kUpperR;
  ext.alpha_rad = -1.2;
  ext.f_W = {-20.0, 0.0, 35.0};
  double err = 0, err_lpf = 0, fmax = 0;
  RunCore(&ext, false, 0.3, 0.1, &err, &err_lpf, &fmax);
  EXPECT_LT(err_lpf, 0.01 * fmax) << "error " << err_lpf << " of " << fmax;
}

TEST_F(ObserverTest, NearZeroWithoutForce) {
  double err = 0, err_lpf = 0, fmax = 0;
  RunCore(nullptr, false, 0.3, 0.1, &err, &err_lpf, &fmax);
  EXPECT_LT(err, 5e-3);  // N or N m, while PD + 0.3 N m sinusoids swing the legs, robot falling
}

// Whole estimator (velocity filter, attitude, accelerometer) on the model's own noise-free
// sensors: leg wrench within 3 % of the force's scale after the warm-up.
TEST_F(ObserverTest, EstimatorLegWrenchOnModelSimulation) {
  test::ModelSim sim(robot, model);
  sim.q = q_nominal;
  test::ExternalForce ext;
  ext.leg = kLF;
  ext.segment = RimSegment::kToe;
  ext.alpha_rad = 0.0;
  ext.f_W = {5.0, 0.0, 50.0};
  const test::TorqueFn torques = Torques(&sim, &ext, true, 0.1);
  EstimatorConfig cfg = config;
  cfg.localisation.enabled = false;
  Estimator est(robot, cfg);
  ContactEstimate out;
  double worst_leg = 0.0, worst_free = 0.0, worst_base = 0.0, scale = 0.0;
  for (int k = 0; k <= 80; ++k) {
    const double t = k * dt;
    const VecQ tau = torques(t, sim.q, sim.qd);
    const VecQ te = sim.ExternalGeneralized(sim.q, ext);
    est.Step(sim.Sample(k, t, tau, &ext), &out);
    if (t >= 5.0 / lambda + 0.01) {
      const LegEstimate& lf = out.legs[kLF];
      scale = std::max(scale, te.segment<2>(ThetaIndex(kLF)).norm());
      worst_leg = std::max({worst_leg, std::abs(lf.tau_beta_nm - te[BetaIndex(kLF)]),
                            std::abs(lf.f_theta_nm - te[ThetaIndex(kLF)])});
      for (int leg = 1; leg < kNumLegs; ++leg)
        worst_free = std::max(
            {worst_free, std::abs(out.legs[leg].tau_beta_nm), std::abs(out.legs[leg].f_theta_nm)});
      worst_base =
          std::max({worst_base, std::abs(out.w_body[0] - te[0]), std::abs(out.w_body[1] - te[1])});
    }
    sim.Advance(t, dt, 10, torques, &ext);
  }
  EXPECT_GT(scale, 5.0);
  EXPECT_LT(worst_leg, 0.03 * scale);
  EXPECT_LT(worst_free, 0.03 * scale);
  EXPECT_LT(worst_base, 0.03 * 50.0);
}

}  // namespace
}  // namespace legwheel
