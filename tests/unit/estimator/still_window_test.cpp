// The stillness prior's window (still_window.hpp): the displacement inputs it gives a stance
// leg from the angles, the gyro and the other legs' remembered contacts.
#include "still_window.hpp"

#include <gtest/gtest.h>

namespace legwheel {
namespace {

constexpr double kDt = 0.001;

StillWindow MakeWindow(const LocalisationConfig& c) {
  std::array<Eigen::Vector3d, kNumLegs> hips;
  hips[0] = {0.22, 0.19, 0.0};
  hips[1] = {0.22, -0.19, 0.0};
  hips[2] = {-0.22, -0.19, 0.0};
  hips[3] = {-0.22, 0.19, 0.0};
  return StillWindow(c, kDt, hips, 0.119);
}

// A remembered contact with an identity Jacobian and force_n along z.
LegContactPoint Contact(double force_n) {
  LegContactPoint cp;
  cp.p_HoC_H = {0.0, -0.3};
  cp.J_eta = Mat2::Identity();
  cp.f_contact_H = {0.0, force_n};
  cp.valid = true;
  return cp;
}

// Steps the window n samples, every leg in stance, the gyro at zero; theta of legs 1-3 rises
// by theta_step_rad per sample, leg 0's angles stay; every leg's contact remembered.
void StepStill(StillWindow* w, int n, double theta_step_rad, double force_n) {
  for (int i = 0; i < n; ++i) {
    VecQ q = VecQ::Zero();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      q[ThetaIndex(leg)] = 1.0 + (leg == 0 ? 0.0 : theta_step_rad * i);
      q[BetaIndex(leg)] = 0.1;
    }
    w->Update(q, {0.0, 0.0, 0.0}, {true, true, true, true});
    w->ForgetContacts();
    for (int leg = 0; leg < kNumLegs; ++leg) w->Remember(leg, Contact(force_n));
  }
}

TEST(StillWindow, GivesNoTermBeforeTheLegWasInStanceOverTheWindow) {
  const LocalisationConfig c;  // 0.1 s window, 0.02 s means
  StillWindow w = MakeWindow(c);
  StepStill(&w, 110, 0.0, 100.0);  // 110 < 100 + 20 + 1 samples
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  EXPECT_EQ(in.still_gain, 0.0);
}

TEST(StillWindow, ARobotAtRestGivesNoDisplacementAndTheFullGain) {
  const LocalisationConfig c;
  StillWindow w = MakeWindow(c);
  StepStill(&w, 200, 0.0, 100.0);  // 100 N above still_force_n (40 N)
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  EXPECT_NEAR(in.d_hip_B.norm(), 0.0, 1e-12);
  EXPECT_NEAR(in.dtheta_rad, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(in.still_gain, 1.0);
}

TEST(StillWindow, TheOtherLegsJointMotionGivesTheHipsDisplacement) {
  const LocalisationConfig c;
  StillWindow w = MakeWindow(c);
  const double step_rad = 1e-5;
  StepStill(&w, 200, step_rad, 100.0);
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  // Their material points (J = I) held fixed: the body moved by -J dq, dq = step x 100 samples.
  EXPECT_NEAR(in.d_hip_B.x(), -step_rad * 100.0, 1e-9);
  EXPECT_NEAR(in.d_hip_B.y(), 0.0, 1e-12);
}

TEST(StillWindow, TheGainFollowsTheLoadBelowStillForce) {
  const LocalisationConfig c;
  StillWindow w = MakeWindow(c);
  StepStill(&w, 200, 0.0, 0.5 * c.still_force_n);
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  EXPECT_DOUBLE_EQ(in.still_gain, 0.5);
}

TEST(StillWindow, AForgottenContactGivesNoGain) {
  const LocalisationConfig c;
  StillWindow w = MakeWindow(c);
  StepStill(&w, 200, 0.0, 100.0);
  w.Forget(0);
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  EXPECT_EQ(in.still_gain, 0.0);
}

TEST(StillWindow, ASwingSampleRestartsTheLegsStanceAge) {
  const LocalisationConfig c;
  StillWindow w = MakeWindow(c);
  StepStill(&w, 200, 0.0, 100.0);
  VecQ q = VecQ::Zero();
  w.Update(q, {0.0, 0.0, 0.0}, {false, true, true, true});
  w.Remember(0, Contact(100.0));
  StanceLegInput in;
  w.Input(0, 1.0, &in);
  EXPECT_EQ(in.still_gain, 0.0);
}

}  // namespace
}  // namespace legwheel
