// Test helper: integrates the simplified model's own equations of motion (RK4) with motor
// torques and an external force at a rim point, and makes the SensorSample an ideal
// (noise-free unless asked) robot of that model would give.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <functional>
#include <random>

#include "legwheel/estimator/dynamics.hpp"
#include "legwheel/rim.hpp"

namespace legwheel::test {

struct ExternalForce {
  int leg = 0;
  RimSegment segment = RimSegment::kToe;
  double alpha_rad = 0.0;
  Eigen::Vector3d f_W{0, 0, 0};  ///< force on the leg in {W'}, N
};

/// Generalized motor torques (12, zero on the base rows) as a function of (t, q, qd).
using TorqueFn = std::function<VecQ(double, const VecQ&, const VecQ&)>;

class ModelSim {
 public:
  ModelSim(const RobotDescription& robot, const DynamicsModel& model)
      : robot_(robot), model_(model) {}

  /// Generalized external force of `ext` at state q.
  VecQ ExternalGeneralized(const VecQ& q, const ExternalForce& ext) const {
    const RimPoint rp = ComputeRimPoint(robot_.linkage, ext.segment, ext.alpha_rad,
                                        q[ThetaIndex(ext.leg)], q[BetaIndex(ext.leg)]);
    const auto J = LegPointJacobianW(model_, q, ext.leg, rp.p_H, rp.J_eta);
    return J.transpose() * ext.f_W;
  }

  /// qdd from M qdd = S^T tau + dT/dq - Mdot qd - g + tau_ext.
  VecQ Acceleration(const VecQ& q, const VecQ& qd, const VecQ& tau, const VecQ& tau_ext) const {
    MatQ M, Md;
    VecQ dT, g;
    ComputeMassMatrix(model_, q, &M);
    MassMatrixRate(model_, q, qd, &Md);
    KineticEnergyGradient(model_, q, qd, &dT);
    GravityVector(model_, q, &g);
    const VecQ rhs = tau + dT - Md * qd - g + tau_ext;
    return M.ldlt().solve(rhs);
  }

  /// One RK4 step of length h from time t with motor torques tau(t) (generalized, 12, a
  /// smooth function of time, so the torque sampled at a sensor instant is the applied one).
  void Step(double t, double h, const TorqueFn& tau, const ExternalForce* ext) {
    auto f = [&](double tt, const VecQ& q, const VecQ& qd) {
      const VecQ te = ext ? ExternalGeneralized(q, *ext) : VecQ::Zero().eval();
      return Acceleration(q, qd, tau(tt, q, qd), te);
    };
    const VecQ k1v = f(t, q, qd), k1q = qd;
    const VecQ k2v = f(t + 0.5 * h, q + 0.5 * h * k1q, qd + 0.5 * h * k1v),
               k2q = qd + 0.5 * h * k1v;
    const VecQ k3v = f(t + 0.5 * h, q + 0.5 * h * k2q, qd + 0.5 * h * k2v),
               k3q = qd + 0.5 * h * k2v;
    const VecQ k4v = f(t + h, q + h * k3q, qd + h * k3v), k4q = qd + h * k3v;
    q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  /// Advances one sensor period dt in `sub` RK4 steps.
  void Advance(double t, double dt, int sub, const TorqueFn& tau, const ExternalForce* ext) {
    for (int j = 0; j < sub; ++j) Step(t + j * dt / sub, dt / sub, tau, ext);
  }

  /// The sensor sample of the current state (motor torques = the generalized tau mapped back).
  SensorSample Sample(uint64_t seq, double t, const VecQ& tau, const ExternalForce* ext,
                      std::mt19937* rng = nullptr, double noise_scale = 0.0) const {
    const VecQ te = ext ? ExternalGeneralized(q, *ext) : VecQ::Zero().eval();
    const VecQ qdd = Acceleration(q, qd, tau, te);
    SensorSample s;
    s.seq = seq;
    s.stamp_s = t;
    std::normal_distribution<double> n01(0.0, 1.0);
    auto noise = [&](double sd) { return rng ? noise_scale * sd * n01(*rng) : 0.0; };
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const MotorAngles m = ToMotorAngles({q[ThetaIndex(leg)], q[BetaIndex(leg)]}, model_.theta0);
      s.motor_angle_rad[2 * leg] = m.phi_R_rad + noise(0.0015);
      s.motor_angle_rad[2 * leg + 1] = m.phi_L_rad + noise(0.0015);
      const double tt = tau[ThetaIndex(leg)], tb = tau[BetaIndex(leg)];
      s.motor_torque_nm[2 * leg] = 0.5 * (tt + tb) + noise(0.01);
      s.motor_torque_nm[2 * leg + 1] = 0.5 * (tb - tt) + noise(0.01);
    }
    const double r = q[kIdxRoll], p = q[kIdxPitch];
    const Eigen::Matrix3d R = BaseRotation(r, p);
    const Eigen::Vector3d w = GyroFromEulerRates(r, qd[kIdxRoll], qd[kIdxPitch]);
    const Eigen::Vector3d f_W(qdd[kIdxX], 0.0, qdd[kIdxZ] + model_.gravity);
    const Eigen::Vector3d f_B = R.transpose() * f_W;
    for (int i = 0; i < 3; ++i) {
      s.gyro_B[i] = w[i] + noise(0.01);
      s.accel_B[i] = f_B[i] + noise(0.008);
    }
    const double dr = noise(0.00873), dp = noise(0.00873);
    const Eigen::Quaterniond qu(BaseRotation(r + dr, p + dp));
    s.q_WB = {qu.w(), qu.x(), qu.y(), qu.z()};
    return s;
  }

  VecQ q = VecQ::Zero();
  VecQ qd = VecQ::Zero();

 private:
  const RobotDescription& robot_;
  const DynamicsModel& model_;
};

/// A standing-like configuration: theta 60..110 deg, beta near 0, small roll/pitch.
inline VecQ NominalPose(double theta_deg = 90.0) {
  VecQ q = VecQ::Zero();
  q[kIdxZ] = 0.3;
  q[kIdxRoll] = 0.03;
  q[kIdxPitch] = -0.02;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[ThetaIndex(leg)] = (theta_deg + 5.0 * leg) * M_PI / 180.0;
    q[BetaIndex(leg)] = 0.05 * (leg - 1.5);
  }
  return q;
}

}  // namespace legwheel::test
