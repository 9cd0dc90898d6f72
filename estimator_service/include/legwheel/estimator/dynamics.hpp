// The simplified 12-DOF model of paper Sec. II-B: a 4-DOF floating base (x, z, roll, pitch)
// plus four RP legs whose mass m_l sits on the leg axis at R_m(theta) from the hip, with
// inertia I_c(theta) about its COM (4th-order fits, paper eqs. 2-3).
//
// Generalized coordinates (12, this order, used by every estimator file):
//   q = [x, z, roll, pitch, theta_LF, beta_LF, theta_RF, beta_RF, theta_RH, beta_RH,
//        theta_LH, beta_LH]
//   x, z: body COM in the heading frame {W'} ({W} turned by the yaw, so yaw drops out), m.
//   roll, pitch: R_W'B = Ry(pitch) Rx(roll) (ZYX Euler angles with yaw removed), rad.
//   theta_i, beta_i: the leg's linkage angles (paper eq. 1), rad.
// Why (theta, beta) and not the paper's (beta, R_m): dR_m/dtheta vanishes near wheel mode
// (R_m is not monotonic there), so R_m is not a coordinate there; with theta the Lagrangian is
// smooth everywhere, the motor torque map is constant (tau_theta = tau_R - tau_L, tau_beta =
// tau_R + tau_L) and F_Rm = tau_theta / (dR_m/dtheta) is reported only where it is defined.
//
// Energies (3-D kinematics of the 4-DOF base, legs moving in planes parallel to the body x-z):
//   T = 1/2 m_b (xd^2 + zd^2) + 1/2 w_B^T I_b w_B
//     + sum_i [ 1/2 m_l |v_Ci|^2 + 1/2 I_c(theta_i) (w_B,y - betad_i)^2 ]
//   V = g (m_total z + m_l sum_i (R_W'B c_i)_z),  c_i = p_BoH_B + R_m(theta_i) (sin b, 0, -cos b)
// with w_B = (rolld, pitchd cos roll, -pitchd sin roll) and (beta > 0 turns the leg about -y).
// M(q) = d^2T/dqd^2 is built from the COM Jacobians; dT/dq and g = dV/dq are exact
// (forward-mode dual numbers), so dT/dq also carries the dI_c/dtheta terms the paper drops.
// C(q, qd)^T qd = dT/dq, which is all the observer needs; CoriolisMatrix() (Christoffel
// symbols) is provided for tests and offline use.
#pragma once

#include <Eigen/Core>
#include <array>

#include "legwheel/mass_properties.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/types.hpp"

namespace legwheel {

constexpr int kNumDof = 12;
constexpr int kNumBaseDof = 4;
constexpr int kIdxX = 0, kIdxZ = 1, kIdxRoll = 2, kIdxPitch = 3;
/// Index of theta_i / beta_i in q.
constexpr int ThetaIndex(int leg) { return 4 + 2 * leg; }
constexpr int BetaIndex(int leg) { return 5 + 2 * leg; }

using VecQ = Eigen::Matrix<double, kNumDof, 1>;
using MatQ = Eigen::Matrix<double, kNumDof, kNumDof>;
using Vec4 = Eigen::Matrix<double, 4, 1>;

/// Constant parameters of the simplified model, built once from the robot description.
struct DynamicsModel {
  double m_body = 0.0;              ///< kg
  double m_leg = 0.0;               ///< kg, each leg
  double m_total = 0.0;             ///< kg
  double gravity = 9.81;            ///< m/s^2
  Eigen::Vector3d I_body{0, 0, 0};  ///< principal inertia of the body about its COM, {B}, kg m^2
  std::array<Eigen::Vector3d, kNumLegs> p_BoH_B;  ///< hips from the body COM, {B}, m
  Poly4 R_m;                                      ///< m, of theta (rad)
  Poly4 dR_m;                                     ///< dR_m/dtheta as a polynomial, m/rad
  Poly4 I_c;                                      ///< kg m^2
  Poly4 dI_c;                                     ///< kg m^2/rad
  double theta_min = 0.0, theta_max = 0.0;        ///< rad
  double theta0 = 0.0;  ///< wheel-mode theta, rad (motor map, paper eq. 1)
};

/// Fits R_m, I_c (FitMassProperties) and copies masses, inertia and hips.
DynamicsModel MakeDynamicsModel(const RobotDescription& robot);

/// R_W'B = Ry(pitch) Rx(roll).
Eigen::Matrix3d BaseRotation(double roll_rad, double pitch_rad);

/// Mass matrix M(q), 12x12, symmetric positive definite. q: generalized coordinates (12).
void ComputeMassMatrix(const DynamicsModel& model, const VecQ& q, MatQ* M);

/// Kinetic energy T(q, qd), J.
double KineticEnergy(const DynamicsModel& model, const VecQ& q, const VecQ& qd);
/// Potential energy V(q), J.
double PotentialEnergy(const DynamicsModel& model, const VecQ& q);

/// dT/dq at (q, qd) (= C(q, qd)^T qd), 12. Rows x, z are zero (T does not depend on them).
/// Pass qd with qd_x = qd_z = 0 to get dT_r/dq of the accelerometer formulation.
void KineticEnergyGradient(const DynamicsModel& model, const VecQ& q, const VecQ& qd, VecQ* dT_dq);

/// Gravity vector g(q) = dV/dq, 12.
void GravityVector(const DynamicsModel& model, const VecQ& q, VecQ* g);

/// S^T tau: generalized actuator forces from the eight motor torques [tau_R, tau_L] per leg.
void MotorGeneralizedForces(const std::array<double, kNumMotors>& motor_torque_nm, VecQ* tau);

/// dM/dq_k (12x12). Offline/tests.
void MassMatrixPartial(const DynamicsModel& model, const VecQ& q, int k, MatQ* dM_dqk);
/// Mdot = sum_k dM/dq_k qd_k (one dual pass). Used by the model simulation in the tests.
void MassMatrixRate(const DynamicsModel& model, const VecQ& q, const VecQ& qd, MatQ* Mdot);
/// Christoffel-symbol Coriolis matrix C(q, qd) such that Mdot - 2C is skew-symmetric.
void CoriolisMatrix(const DynamicsModel& model, const VecQ& q, const VecQ& qd, MatQ* C);

/// Jacobian (3x12) of a point fixed to leg `leg`'s linkage at hip-frame position p_H (x, z),
/// with dp_H/d(theta, beta) = J_eta_H (2x2), of the point's velocity in {W'} (the heading
/// frame). Its transpose maps a force in {W'} at that point to generalized forces.
Eigen::Matrix<double, 3, kNumDof> LegPointJacobianW(const DynamicsModel& model, const VecQ& q,
                                                    int leg, const Eigen::Vector2d& p_H,
                                                    const Eigen::Matrix2d& J_eta_H);

/// Position in {W'} of hip-frame point p_H of leg `leg`, m.
Eigen::Vector3d LegPointPositionW(const DynamicsModel& model, const VecQ& q, int leg,
                                  const Eigen::Vector2d& p_H);

/// Body-rate kinematics: the model's (rolld, pitchd) from the body angular velocity w_B
/// (full ZYX Euler rates with the yaw rate dropped), and the inverse map used by simulations:
/// w_B = (rolld, pitchd cos roll, -pitchd sin roll).
Eigen::Vector2d EulerRatesFromGyro(double roll_rad, double pitch_rad, const Eigen::Vector3d& w_B);
Eigen::Vector3d GyroFromEulerRates(double roll_rad, double rolld, double pitchd);

}  // namespace legwheel
