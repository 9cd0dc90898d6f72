// Simplified 12-DOF model: mass matrix, energies and their exact gradients (see dynamics.hpp).
#include "legwheel/estimator/dynamics.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "legwheel/dual.hpp"

namespace legwheel {
namespace {

template <class S>
S PolyEval(const Poly4& p, const S& t) {
  return p.c[0] + t * (p.c[1] + t * (p.c[2] + t * (p.c[3] + t * p.c[4])));
}

// Per-leg terms at (roll, pitch, theta, beta). Columns of A and a follow the leg's local
// velocity vector u = [xd, zd, rolld, pitchd, thetad, betad].
template <class S>
struct LegTerms {
  S A[3][6];  // body-frame COM velocity Jacobian v_C_B = A u
  S a[6];     // leg angular rate about +y: a u
  S I_c;      // kg m^2
  S com_z_W;  // (R c)_z: COM height above the body COM in {W'}, m
};

template <class S>
void ComputeLegTerms(const DynamicsModel& m, int leg, const S& roll, const S& pitch, const S& theta,
                     const S& beta, LegTerms<S>* t) {
  using std::cos;
  using std::sin;
  const S cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
  const S cb = cos(beta), sb = sin(beta);
  const S Rm = PolyEval(m.R_m, theta);
  const S dRm = PolyEval(m.dR_m, theta);
  const Eigen::Vector3d& h = m.p_BoH_B[leg];
  const S cx = h.x() + Rm * sb;
  const S cy = S(h.y());
  const S cz = h.z() - Rm * cb;
  // xd column: R^T e_x; zd column: R^T e_z (R = Ry(p) Rx(r)).
  t->A[0][0] = cp;
  t->A[1][0] = sr * sp;
  t->A[2][0] = cr * sp;
  t->A[0][1] = -sp;
  t->A[1][1] = sr * cp;
  t->A[2][1] = cr * cp;
  // rolld: w = e_x -> w x c = (0, -cz, cy).
  t->A[0][2] = S(0.0);
  t->A[1][2] = -cz;
  t->A[2][2] = cy;
  // pitchd: w = (0, cos r, -sin r).
  t->A[0][3] = cr * cz + sr * cy;
  t->A[1][3] = -(sr * cx);
  t->A[2][3] = -(cr * cx);
  // thetad: dR_m (sin b, 0, -cos b); betad: R_m (cos b, 0, sin b).
  t->A[0][4] = dRm * sb;
  t->A[1][4] = S(0.0);
  t->A[2][4] = -(dRm * cb);
  t->A[0][5] = Rm * cb;
  t->A[1][5] = S(0.0);
  t->A[2][5] = Rm * sb;
  for (int k = 0; k < 6; ++k) t->a[k] = S(0.0);
  t->a[3] = cr;
  t->a[5] = S(-1.0);
  t->I_c = PolyEval(m.I_c, theta);
  t->com_z_W = -(sp * cx) + cp * (sr * cy + cr * cz);
}

inline void LegDofs(int leg, int idx[6]) {
  idx[0] = kIdxX;
  idx[1] = kIdxZ;
  idx[2] = kIdxRoll;
  idx[3] = kIdxPitch;
  idx[4] = ThetaIndex(leg);
  idx[5] = BetaIndex(leg);
}

// M with scalar S (double or dual), into a 12x12 array.
template <class S>
void MassMatrixT(const DynamicsModel& m, const S q[kNumDof], S M[kNumDof][kNumDof]) {
  for (int i = 0; i < kNumDof; ++i)
    for (int j = 0; j < kNumDof; ++j) M[i][j] = S(0.0);
  using std::cos;
  using std::sin;
  // Body.
  M[kIdxX][kIdxX] = S(m.m_total);
  M[kIdxZ][kIdxZ] = S(m.m_total);
  const S cr = cos(q[kIdxRoll]), sr = sin(q[kIdxRoll]);
  M[kIdxRoll][kIdxRoll] = S(m.I_body.x());
  M[kIdxPitch][kIdxPitch] = m.I_body.y() * (cr * cr) + m.I_body.z() * (sr * sr);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegTerms<S> t;
    ComputeLegTerms(m, leg, q[kIdxRoll], q[kIdxPitch], q[ThetaIndex(leg)], q[BetaIndex(leg)], &t);
    int idx[6];
    LegDofs(leg, idx);
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) {
        if (i < 2 && j < 2) continue;  // translation block: m_leg I, already in m_total
        S s = t.I_c * (t.a[i] * t.a[j]);
        for (int r = 0; r < 3; ++r) s += m.m_leg * (t.A[r][i] * t.A[r][j]);
        M[idx[i]][idx[j]] += s;
        if (i != j) M[idx[j]][idx[i]] += s;
      }
    }
  }
}

// T_leg with dual (roll, pitch, theta, beta) and double velocities.
template <class S>
S LegKinetic(const DynamicsModel& m, int leg, const S& roll, const S& pitch, const S& theta,
             const S& beta, const double u[6], S* com_z_W) {
  LegTerms<S> t;
  ComputeLegTerms(m, leg, roll, pitch, theta, beta, &t);
  S T(0.0);
  for (int r = 0; r < 3; ++r) {
    S v(0.0);
    for (int k = 0; k < 6; ++k) v += u[k] * t.A[r][k];
    T += 0.5 * m.m_leg * (v * v);
  }
  S w(0.0);
  for (int k = 0; k < 6; ++k) w += u[k] * t.a[k];
  T += 0.5 * (t.I_c * (w * w));
  *com_z_W = t.com_z_W;
  return T;
}

void LegVelocity(const VecQ& qd, int leg, double u[6]) {
  u[0] = qd[kIdxX];
  u[1] = qd[kIdxZ];
  u[2] = qd[kIdxRoll];
  u[3] = qd[kIdxPitch];
  u[4] = qd[ThetaIndex(leg)];
  u[5] = qd[BetaIndex(leg)];
}

Poly4 Derivative(const Poly4& p) {
  Poly4 d;
  d.c = {p.c[1], 2.0 * p.c[2], 3.0 * p.c[3], 4.0 * p.c[4], 0.0};
  return d;
}

}  // namespace

DynamicsModel MakeDynamicsModel(const RobotDescription& robot) {
  DynamicsModel m;
  m.m_body = robot.body.mass_kg;
  m.m_leg = robot.LegMass();
  m.m_total = robot.TotalMass();
  m.gravity = robot.gravity_mps2;
  m.I_body = robot.body.BoxInertia();
  m.p_BoH_B = robot.p_BoH_B;
  const MassFits fits = FitMassProperties(robot);
  m.R_m = fits.R_m;
  m.I_c = fits.I_c;
  m.dR_m = Derivative(fits.R_m);
  m.dI_c = Derivative(fits.I_c);
  m.theta_min = robot.theta_min;
  m.theta_max = robot.theta_max;
  m.theta0 = robot.linkage.theta0;
  return m;
}

Eigen::Matrix3d BaseRotation(double roll, double pitch) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d Ry, Rx;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  return Ry * Rx;
}

void ComputeMassMatrix(const DynamicsModel& model, const VecQ& q, MatQ* M) {
  double qa[kNumDof];
  for (int i = 0; i < kNumDof; ++i) qa[i] = q[i];
  double Ma[kNumDof][kNumDof];
  MassMatrixT<double>(model, qa, Ma);
  for (int i = 0; i < kNumDof; ++i)
    for (int j = 0; j < kNumDof; ++j) (*M)(i, j) = Ma[i][j];
}

double KineticEnergy(const DynamicsModel& m, const VecQ& q, const VecQ& qd) {
  const double cr = std::cos(q[kIdxRoll]), sr = std::sin(q[kIdxRoll]);
  double T =
      0.5 * m.m_body * (qd[kIdxX] * qd[kIdxX] + qd[kIdxZ] * qd[kIdxZ]) +
      0.5 * m.I_body.x() * qd[kIdxRoll] * qd[kIdxRoll] +
      0.5 * (m.I_body.y() * cr * cr + m.I_body.z() * sr * sr) * qd[kIdxPitch] * qd[kIdxPitch];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    double u[6];
    LegVelocity(qd, leg, u);
    double z = 0.0;
    T += LegKinetic<double>(m, leg, q[kIdxRoll], q[kIdxPitch], q[ThetaIndex(leg)],
                            q[BetaIndex(leg)], u, &z);
  }
  return T;
}

double PotentialEnergy(const DynamicsModel& m, const VecQ& q) {
  double V = m.m_total * m.gravity * q[kIdxZ];
  for (int leg = 0; leg < kNumLegs; ++leg) {
    LegTerms<double> t;
    ComputeLegTerms<double>(m, leg, q[kIdxRoll], q[kIdxPitch], q[ThetaIndex(leg)],
                            q[BetaIndex(leg)], &t);
    V += m.m_leg * m.gravity * t.com_z_W;
  }
  return V;
}

namespace {
// dT/dq and dV/dq together: one Dual<4> pass per leg.
void EnergyGradients(const DynamicsModel& m, const VecQ& q, const VecQ* qd, VecQ* dT, VecQ* g) {
  using D = Dual<4>;
  if (dT) dT->setZero();
  if (g) g->setZero();
  const D roll = D::Var(q[kIdxRoll], 0), pitch = D::Var(q[kIdxPitch], 1);
  if (dT) {
    const double cr = std::cos(q[kIdxRoll]), sr = std::sin(q[kIdxRoll]);
    const double pd = (*qd)[kIdxPitch];
    (*dT)[kIdxRoll] = pd * pd * cr * sr * (m.I_body.z() - m.I_body.y());
  }
  if (g) (*g)[kIdxZ] = m.m_total * m.gravity;
  const double zero_u[6] = {0, 0, 0, 0, 0, 0};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const D theta = D::Var(q[ThetaIndex(leg)], 2), beta = D::Var(q[BetaIndex(leg)], 3);
    double u[6];
    if (qd) LegVelocity(*qd, leg, u);
    D z;
    const D T = LegKinetic<D>(m, leg, roll, pitch, theta, beta, qd ? u : zero_u, &z);
    const int idx[4] = {kIdxRoll, kIdxPitch, ThetaIndex(leg), BetaIndex(leg)};
    for (int k = 0; k < 4; ++k) {
      if (dT) (*dT)[idx[k]] += T.d[k];
      if (g) (*g)[idx[k]] += m.m_leg * m.gravity * z.d[k];
    }
  }
}
}  // namespace

void KineticEnergyGradient(const DynamicsModel& model, const VecQ& q, const VecQ& qd, VecQ* dT_dq) {
  EnergyGradients(model, q, &qd, dT_dq, nullptr);
}

void GravityVector(const DynamicsModel& model, const VecQ& q, VecQ* g) {
  EnergyGradients(model, q, nullptr, nullptr, g);
}

void MotorGeneralizedForces(const std::array<double, kNumMotors>& tau_m, VecQ* tau) {
  tau->setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double tR = tau_m[2 * leg], tL = tau_m[2 * leg + 1];
    (*tau)[ThetaIndex(leg)] = tR - tL;
    (*tau)[BetaIndex(leg)] = tR + tL;
  }
}

void MassMatrixPartial(const DynamicsModel& model, const VecQ& q, int k, MatQ* dM) {
  using D = Dual<1>;
  D qa[kNumDof];
  for (int i = 0; i < kNumDof; ++i) qa[i] = i == k ? D::Var(q[i], 0) : D(q[i]);
  D Ma[kNumDof][kNumDof];
  MassMatrixT<D>(model, qa, Ma);
  for (int i = 0; i < kNumDof; ++i)
    for (int j = 0; j < kNumDof; ++j) (*dM)(i, j) = Ma[i][j].d[0];
}

void MassMatrixRate(const DynamicsModel& model, const VecQ& q, const VecQ& qd, MatQ* Mdot) {
  using D = Dual<1>;
  D qa[kNumDof];
  for (int i = 0; i < kNumDof; ++i) {
    qa[i] = D(q[i]);
    qa[i].d[0] = qd[i];
  }
  D Ma[kNumDof][kNumDof];
  MassMatrixT<D>(model, qa, Ma);
  for (int i = 0; i < kNumDof; ++i)
    for (int j = 0; j < kNumDof; ++j) (*Mdot)(i, j) = Ma[i][j].d[0];
}

void CoriolisMatrix(const DynamicsModel& model, const VecQ& q, const VecQ& qd, MatQ* C) {
  std::array<MatQ, kNumDof> dM;
  for (int k = 0; k < kNumDof; ++k) MassMatrixPartial(model, q, k, &dM[k]);
  C->setZero();
  for (int i = 0; i < kNumDof; ++i)
    for (int j = 0; j < kNumDof; ++j) {
      double s = 0.0;
      for (int k = 0; k < kNumDof; ++k)
        s += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](k, j)) * qd[k];
      (*C)(i, j) = s;
    }
}

Eigen::Vector3d LegPointPositionW(const DynamicsModel& m, const VecQ& q, int leg,
                                  const Eigen::Vector2d& p_H) {
  const Eigen::Vector3d c_B = m.p_BoH_B[leg] + Eigen::Vector3d(p_H.x(), 0.0, p_H.y());
  return Eigen::Vector3d(q[kIdxX], 0.0, q[kIdxZ]) + BaseRotation(q[kIdxRoll], q[kIdxPitch]) * c_B;
}

Eigen::Matrix<double, 3, kNumDof> LegPointJacobianW(const DynamicsModel& m, const VecQ& q, int leg,
                                                    const Eigen::Vector2d& p_H,
                                                    const Eigen::Matrix2d& J_eta_H) {
  const double roll = q[kIdxRoll];
  const Eigen::Matrix3d R = BaseRotation(roll, q[kIdxPitch]);
  const Eigen::Vector3d c = m.p_BoH_B[leg] + Eigen::Vector3d(p_H.x(), 0.0, p_H.y());
  Eigen::Matrix<double, 3, kNumDof> J = Eigen::Matrix<double, 3, kNumDof>::Zero();
  J(0, kIdxX) = 1.0;
  J(2, kIdxZ) = 1.0;
  const Eigen::Vector3d w_roll(1.0, 0.0, 0.0), w_pitch(0.0, std::cos(roll), -std::sin(roll));
  J.col(kIdxRoll) = R * w_roll.cross(c);
  J.col(kIdxPitch) = R * w_pitch.cross(c);
  J.col(ThetaIndex(leg)) = R * Eigen::Vector3d(J_eta_H(0, 0), 0.0, J_eta_H(1, 0));
  J.col(BetaIndex(leg)) = R * Eigen::Vector3d(J_eta_H(0, 1), 0.0, J_eta_H(1, 1));
  return J;
}

Eigen::Vector2d EulerRatesFromGyro(double roll, double pitch, const Eigen::Vector3d& w) {
  const double cr = std::cos(roll), sr = std::sin(roll), tp = std::tan(pitch);
  return {w.x() + sr * tp * w.y() + cr * tp * w.z(), cr * w.y() - sr * w.z()};
}

Eigen::Vector3d GyroFromEulerRates(double roll, double rolld, double pitchd) {
  return {rolld, pitchd * std::cos(roll), -pitchd * std::sin(roll)};
}

}  // namespace legwheel
