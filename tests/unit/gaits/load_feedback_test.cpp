// The gaits' per-leg load feedback: the force estimate from torques, the extension of an
// unloaded stance leg and its bounds, the hold of a loaded one, the shortening of an overloaded
// one, the fade in swing, the late-swing hold, the mid-swing lift, the swing strike, the hind
// legs' window, the levelling and the off switch.
#include "legwheel/gaits/load_feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "gait_test_util.hpp"
#include "legwheel/gaits/gait_plan.hpp"
#include "legwheel/rim.hpp"

namespace legwheel::gaits {
namespace {

using test::Robot;

constexpr double kDt = 1e-3;

// The trot with the load feedback set here (not the shipped tuning): extension at 0.1 m/s below
// 0.5 x the mean until 0.8 x the mean, from 30 to 75 % of the stance.
Gait TrotWithLoadFeedback() {
  Gait g = LoadGait(GaitFilePath("trot"));
  LoadFeedback& f = g.load_feedback;
  f = LoadFeedback{};
  f.extend_rate_mps = 0.1;
  f.low_share = 0.5;
  f.target_share = 0.8;
  f.high_share = 0.0;
  f.max_extend_m = 0.02;
  f.max_shorten_m = 0.01;
  f.stance_from = 0.3;
  f.stance_to = 0.75;
  f.stance_from_hind = 0.3;
  f.stance_to_hind = 0.75;
  f.early_contact_n = 0.0;
  f.fade_fraction = 0.5;
  f.filter_s = 0.005;
  f.level_roll_gain = 0.0;
  f.level_pitch_gain = 0.0;
  return g;
}

// Sets the motor angles of `leg` to `a` and its torques to those that balance a ground force
// (fx_n forward, fz_n up, hip frame) at the toe's lowest point (level body): tau_eta = -J^T F.
void SetLeg(const RobotDescription& robot, int leg, const LegAngles& a, double fz_n,
            SensorSample* s, double fx_n = 0.0) {
  const MotorAngles m = ToMotorAngles(a, robot.linkage.theta0);
  s->motor_angle_rad[2 * leg] = m.phi_R_rad;
  s->motor_angle_rad[2 * leg + 1] = m.phi_L_rad;
  const SegmentPose pose = ComputeSegmentPose(robot, RimSegment::kToe, a);
  const RimPoint p =
      ComputeRimPoint(robot.linkage, RimSegment::kToe, -pose.phi_rad, a.theta_rad, a.beta_rad);
  const Vec2 tau = -p.J_eta.transpose() * Vec2(fx_n, fz_n);
  s->motor_torque_nm[2 * leg] = 0.5 * (tau(0) + tau(1));      // tau_R
  s->motor_torque_nm[2 * leg + 1] = 0.5 * (tau(1) - tau(0));  // tau_L
}

// Runs the loop on the plan from t = 0 to t_end_s at 1 kHz; every leg follows its planned
// angles and carries the vertical force(leg, t) (N) and the fore-aft force fx(leg, t) (N, none
// when fx is empty).
struct Runner {
  GaitPlan plan;
  LoadFeedbackLoop loop;
  std::function<double(int, double)> fx;
  explicit Runner(const Gait& g) : plan(MakeGaitPlan(Robot(), g)), loop(Robot(), g) {}
  std::array<LegAngles, kNumLegs> Step(double t_s,
                                       const std::function<double(int, double)>& force) {
    SensorSample s;
    std::array<LegAngles, kNumLegs> cmd;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      cmd[leg] = PlannedLegAngles(plan, leg, t_s);
      SetLeg(Robot(), leg, cmd[leg], force(leg, t_s), &s, fx ? fx(leg, t_s) : 0.0);
    }
    loop.Update(t_s, s, cmd);
    return cmd;
  }
  void Until(double t0_s, double t1_s, const std::function<double(int, double)>& force) {
    for (double t = t0_s; t < t1_s - 0.5 * kDt; t += kDt) Step(t, force);
  }
};

// Time at stance fraction u of `leg` in its first cycle after t_min_s.
double TimeAtStance(const Gait& g, int leg, double u, double t_min_s) {
  const double phase = u * g.duty_factor;
  double t = (phase - g.phase_offset[leg]) * g.period_s;
  while (t < t_min_s) t += g.period_s;
  return t;
}

// Every leg carries 50 N in planned stance.
double Even(const Gait& g, int leg, double t) { return ScheduledStance(g, leg, t) ? 50.0 : 0.0; }

double ToeZ(const LegAngles& a) {
  return ComputeSegmentPose(Robot(), RimSegment::kToe, a).p_HoC_H.y();
}

double ToeX(const LegAngles& a) {
  return ComputeSegmentPose(Robot(), RimSegment::kToe, a).p_HoC_H.x();
}

// The trot with a swing strike at 100 N from 20 % of the swing, shift at most 6 cm.
Gait TrotWithSwingStrike() {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.strike_contact_n = 100.0;
  g.load_feedback.strike_from = 0.2;
  g.load_feedback.strike_max_shift_m = 0.06;
  return g;
}

TEST(LoadFeedback, ForceFromTorquesIsTheBalancedVerticalForce) {
  const Gait g = TrotWithLoadFeedback();
  Runner run(g);
  run.Step(0.0, [](int leg, double) { return 20.0 + 10.0 * leg; });
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(run.loop.VerticalForceN(leg), 20.0 + 10.0 * leg, 1e-6) << kLegNames[leg];
  }
}

TEST(LoadFeedback, UnloadedStanceLegExtendsAndItsToeMovesDown) {
  const Gait g = TrotWithLoadFeedback();
  Runner run(g);
  const double t_lf = TimeAtStance(g, kLF, 0.7, 2.0);
  run.Until(0.0, t_lf, [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); });
  const double ext = run.loop.ExtensionM(kLF);
  EXPECT_GT(ext, 0.005);
  const LegAngles planned = PlannedLegAngles(run.plan, kLF, t_lf);
  EXPECT_NEAR(ToeZ(run.loop.Adjust(kLF, planned)) - ToeZ(planned), -ext, 1e-6);
}

TEST(LoadFeedback, LegsCarryingTheirShareDoNotMove) {
  const Gait g = TrotWithLoadFeedback();
  Runner run(g);
  run.Until(0.0, 4.0, [&](int leg, double t) { return Even(g, leg, t); });
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_EQ(run.loop.ExtensionM(leg), 0.0) << kLegNames[leg];
    const LegAngles a = PlannedLegAngles(run.plan, leg, 4.0);
    EXPECT_EQ(run.loop.Adjust(leg, a).theta_rad, a.theta_rad);
    EXPECT_EQ(run.loop.Adjust(leg, a).beta_rad, a.beta_rad);
  }
}

TEST(LoadFeedback, ExtensionIsBoundedByMaxExtend) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.extend_rate_mps = 0.5;
  g.load_feedback.max_extend_m = 0.004;
  Runner run(g);
  const double t_lf = TimeAtStance(g, kLF, 0.74, 2.0);
  run.Until(0.0, t_lf, [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); });
  EXPECT_DOUBLE_EQ(run.loop.ExtensionM(kLF), 0.004);
}

TEST(LoadFeedback, ExtendingStopsOnceTheLegCarriesTheTargetShare) {
  const Gait g = TrotWithLoadFeedback();
  Runner run(g);
  // LF carries nothing until 50 % of its stance, then 0.9 x the others' 50 N.
  const double t_half = TimeAtStance(g, kLF, 0.5, 2.0);
  const double t_end = TimeAtStance(g, kLF, 0.74, 2.0);
  const auto force = [&](int leg, double t) {
    if (leg == kLF) return t < t_half ? 0.0 : (ScheduledStance(g, leg, t) ? 45.0 : 0.0);
    return Even(g, leg, t);
  };
  run.Until(0.0, t_half + 0.02, force);  // the force filter settles in 20 ms
  const double ext = run.loop.ExtensionM(kLF);
  EXPECT_GT(ext, 0.0);
  run.Until(t_half + 0.02, t_end, force);
  EXPECT_EQ(run.loop.ExtensionM(kLF), ext);
}

TEST(LoadFeedback, OverloadedStanceLegShortens) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.high_share = 1.2;
  Runner run(g);
  const double t_lf = TimeAtStance(g, kLF, 0.7, 2.0);
  run.Until(0.0, t_lf, [&](int leg, double t) {
    return leg == kLF && ScheduledStance(g, leg, t) ? 150.0 : Even(g, leg, t);
  });
  EXPECT_LT(run.loop.ExtensionM(kLF), -0.002);
}

TEST(LoadFeedback, OffsetFadesToZeroOverTheFadeFractionOfTheSwing) {
  const Gait g = TrotWithLoadFeedback();
  Runner run(g);
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);  // LF's lift-off
  const auto force = [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); };
  run.Until(0.0, t_lo - 0.005, force);
  ASSERT_GT(run.loop.ExtensionM(kLF), 0.0);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  run.Until(t_lo - 0.005, t_lo + 0.25 * t_swing, force);
  EXPECT_GT(run.loop.ExtensionM(kLF), 0.0);
  run.Until(t_lo + 0.25 * t_swing, t_lo + 0.5 * t_swing + kDt, force);
  EXPECT_EQ(run.loop.ExtensionM(kLF), 0.0);
}

TEST(LoadFeedback, LateSwingContactHoldsTheToeWhereItMetTheGround) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.early_contact_n = 20.0;
  g.load_feedback.early_from = 0.6;
  g.load_feedback.max_shorten_m = 0.03;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  const double t_hit = t_lo + 0.8 * t_swing;
  const auto force = [&](int leg, double t) {
    if (leg == kLF) return t >= t_hit ? 60.0 : 0.0;
    return Even(g, leg, t);
  };
  run.Until(0.0, t_hit + 0.01, force);  // the filtered force passes 20 N within 10 ms
  const auto cmd = run.Step(t_hit + 0.01, force);
  const double z_held = ToeZ(run.loop.Adjust(kLF, cmd[kLF]));
  const double t_late = t_lo + 0.98 * t_swing;
  run.Until(t_hit + 0.011, t_late, force);
  const auto cmd_late = run.Step(t_late, force);
  EXPECT_LT(ToeZ(cmd_late[kLF]), z_held - 0.001);  // the plan keeps descending
  EXPECT_NEAR(ToeZ(run.loop.Adjust(kLF, cmd_late[kLF])), z_held, 1e-3);
}

TEST(LoadFeedback, HindLegsRegulateInTheirOwnStanceWindow) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.stance_from_hind = 0.0;
  g.load_feedback.stance_to_hind = 0.3;
  Runner run(g);
  // LF and RH carry nothing; at 25 % of their stance only RH is inside its window.
  const auto force = [&](int leg, double t) {
    return leg == kLF || leg == kRH ? 0.0 : Even(g, leg, t);
  };
  const double t_rh = TimeAtStance(g, kRH, 0.25, 2.0);
  run.Until(0.0, t_rh, force);
  EXPECT_GT(run.loop.ExtensionM(kRH), 0.005);
  Runner run_lf(g);
  const double t_lf = TimeAtStance(g, kLF, 0.25, 2.0);
  run_lf.Until(0.0, t_lf, force);
  EXPECT_EQ(run_lf.loop.ExtensionM(kLF), 0.0);
}

TEST(LoadFeedback, MidSwingContactLiftsTheLegForTheRestOfTheSwing) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.swing_contact_n = 20.0;
  g.load_feedback.swing_lift_rate_mps = 0.2;
  g.load_feedback.swing_from = 0.1;
  g.load_feedback.swing_to = 0.9;
  g.load_feedback.max_shorten_m = 0.02;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  // LF drags over something from 30 to 40 % of its swing.
  const double t_on = t_lo + 0.3 * t_swing, t_off = t_lo + 0.4 * t_swing;
  const auto force = [&](int leg, double t) {
    if (leg == kLF) return t >= t_on && t < t_off ? 60.0 : 0.0;
    return Even(g, leg, t);
  };
  run.Until(0.0, t_off + 0.03, force);  // the filtered force falls below 20 N within 30 ms
  const double lift = -run.loop.ExtensionM(kLF);
  EXPECT_GT(lift, 0.002);
  const double t_late = t_lo + 0.95 * t_swing;
  run.Until(t_off + 0.03, t_late, force);
  const auto cmd = run.Step(t_late, force);
  EXPECT_DOUBLE_EQ(run.loop.ExtensionM(kLF), -lift);
  EXPECT_NEAR(ToeZ(run.loop.Adjust(kLF, cmd[kLF])) - ToeZ(cmd[kLF]), lift, 1e-6);
}

TEST(LoadFeedback, MidSwingLiftIsBoundedByMaxShorten) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.swing_contact_n = 20.0;
  g.load_feedback.swing_lift_rate_mps = 0.5;
  g.load_feedback.max_shorten_m = 0.003;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  run.Until(0.0, t_lo + 0.85 * t_swing, [&](int leg, double t) {
    return leg == kLF && !ScheduledStance(g, leg, t) ? 60.0 : Even(g, leg, t);
  });
  EXPECT_DOUBLE_EQ(run.loop.ExtensionM(kLF), -0.003);
}

TEST(LoadFeedback, SwingLiftCarriesIntoTheStance) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.swing_contact_n = 20.0;
  g.load_feedback.swing_lift_rate_mps = 0.2;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  const double t_on = t_lo + 0.3 * t_swing, t_off = t_lo + 0.4 * t_swing;
  const auto force = [&](int leg, double t) {
    if (leg == kLF) return (t >= t_on && t < t_off) || ScheduledStance(g, leg, t) ? 60.0 : 0.0;
    return Even(g, leg, t);
  };
  run.Until(0.0, t_lo + 0.95 * t_swing, force);
  const double ext_swing = run.loop.ExtensionM(kLF);
  ASSERT_LT(ext_swing, -0.002);
  // Early stance, before the stance window (from 30 %): the lift is held.
  run.Until(t_lo + 0.95 * t_swing, t_lo + t_swing + 0.05 * g.duty_factor * g.period_s, force);
  EXPECT_DOUBLE_EQ(run.loop.ExtensionM(kLF), ext_swing);
}

TEST(LoadFeedback, SwingStrikeKeepsTheToeWhereItIsInTheWorld) {
  Gait g = TrotWithSwingStrike();
  g.load_feedback.max_shorten_m = 0.03;
  g.load_feedback.strike_max_shift_m = 0.1;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  // LF's front meets a bump at half its swing: the ground pushes it back (150 N).
  const double t_hit = t_lo + 0.5 * t_swing;
  run.fx = [&](int leg, double t) { return leg == kLF && t >= t_hit ? -150.0 : 0.0; };
  const auto force = [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); };
  run.Until(0.0, t_hit + 0.01, force);  // the filtered force passes 100 N within 10 ms
  const auto cmd = run.Step(t_hit + 0.01, force);
  const LegAngles a_hit = run.loop.Adjust(kLF, cmd[kLF]);
  const double t_late = t_lo + 0.7 * t_swing;
  run.Until(t_hit + 0.011, t_late, force);
  const auto cmd_late = run.Step(t_late, force);
  const LegAngles a_late = run.loop.Adjust(kLF, cmd_late[kLF]);
  EXPECT_GT(ToeX(cmd_late[kLF]), ToeX(cmd[kLF]) + 0.01);  // the plan swings on
  EXPECT_NEAR(ToeX(a_late), ToeX(a_hit) - g.speed_mps * (t_late - t_hit - 0.01), 1e-3);
  EXPECT_NEAR(ToeZ(a_late), ToeZ(a_hit), 1e-3);  // and it stops descending
}

TEST(LoadFeedback, SwingStrikeIgnoresForcesBeforeItsSwingFraction) {
  const Gait g = TrotWithSwingStrike();
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  // 150 N over the first 15 % of the swing (the lift-off), nothing after it.
  run.fx = [&](int leg, double t) {
    return leg == kLF && t >= t_lo && t < t_lo + 0.15 * t_swing ? -150.0 : 0.0;
  };
  const auto force = [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); };
  run.Until(0.0, t_lo + 0.6 * t_swing, force);
  EXPECT_EQ(run.loop.ShiftM(kLF), 0.0);
}

TEST(LoadFeedback, SwingStrikeShiftIsBoundedByMaxShift) {
  Gait g = TrotWithSwingStrike();
  g.load_feedback.strike_max_shift_m = 0.01;
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  const double t_hit = t_lo + 0.25 * t_swing;
  run.fx = [&](int leg, double t) { return leg == kLF && t >= t_hit ? -150.0 : 0.0; };
  run.Until(0.0, t_lo + 0.95 * t_swing,
            [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); });
  EXPECT_DOUBLE_EQ(run.loop.ShiftM(kLF), -0.01);
}

TEST(LoadFeedback, SwingStrikeShiftCarriesIntoTheStanceAndFadesInTheNextSwing) {
  const Gait g = TrotWithSwingStrike();
  Runner run(g);
  const double t_swing = (1.0 - g.duty_factor) * g.period_s;
  const double t_stance = g.duty_factor * g.period_s;
  const double t_lo = TimeAtStance(g, kLF, 1.0, 2.0);
  const double t_hit = t_lo + 0.5 * t_swing, t_td = t_lo + t_swing;
  run.fx = [&](int leg, double t) { return leg == kLF && t >= t_hit && t < t_td ? -150.0 : 0.0; };
  const auto force = [&](int leg, double t) { return Even(g, leg, t); };
  run.Until(0.0, t_td + 0.1 * t_stance, force);
  const double shift = run.loop.ShiftM(kLF);
  ASSERT_LT(shift, -0.005);
  run.Until(t_td + 0.1 * t_stance, t_td + 0.9 * t_stance, force);
  EXPECT_DOUBLE_EQ(run.loop.ShiftM(kLF), shift);
  run.Until(t_td + 0.9 * t_stance, t_td + t_stance + 0.6 * t_swing, force);
  EXPECT_EQ(run.loop.ShiftM(kLF), 0.0);
}

TEST(LoadFeedback, LevellingExtendsTheLegsOfTheLowSide) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.level_roll_gain = 1.0;
  g.load_feedback.level_deadband_rad = 0.0;
  g.load_feedback.level_filter_s = 0.01;
  g.load_feedback.level_mean_s = 2.0;
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  LoadFeedbackLoop loop(Robot(), g);
  const auto step = [&](double t, double roll_rad) {
    SensorSample s;
    s.q_WB = {std::cos(0.5 * roll_rad), std::sin(0.5 * roll_rad), 0.0, 0.0};
    std::array<LegAngles, kNumLegs> cmd;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      cmd[leg] = PlannedLegAngles(plan, leg, t);
      SetLeg(Robot(), leg, cmd[leg], Even(g, leg, t), &s);
    }
    loop.Update(t, s, cmd);
  };
  for (double t = 0.0; t < 3.0; t += kDt) step(t, 0.0);
  // A sudden roll, left side up: the left legs shorten, the right ones extend.
  for (double t = 3.0; t < 3.1; t += kDt) step(t, 0.05);
  EXPECT_LT(loop.ExtensionM(kLF), -0.002);
  EXPECT_LT(loop.ExtensionM(kLH), -0.002);
  EXPECT_GT(loop.ExtensionM(kRF), 0.002);
  EXPECT_GT(loop.ExtensionM(kRH), 0.002);
}

TEST(LoadFeedback, RateZeroLeavesThePlan) {
  Gait g = TrotWithLoadFeedback();
  g.load_feedback.extend_rate_mps = 0.0;
  Runner run(g);
  EXPECT_FALSE(run.loop.Active());
  run.Until(0.0, 3.0, [&](int leg, double t) { return leg == kLF ? 0.0 : Even(g, leg, t); });
  const LegAngles a = PlannedLegAngles(run.plan, kLF, 3.0);
  EXPECT_EQ(run.loop.ExtensionM(kLF), 0.0);
  EXPECT_EQ(run.loop.Adjust(kLF, a).theta_rad, a.theta_rad);
}

TEST(LoadFeedback, GaitFileRejectsAStanceWindowThatEndsBeforeItStarts) {
  // The shipped trot with its stance window starting at 90 % of the stance.
  std::ifstream in(GaitFilePath("trot"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string yaml = std::regex_replace(text.str(), std::regex("load_stance_from: [0-9.]+"),
                                              "load_stance_from: 0.9");
  ASSERT_NE(yaml, text.str());
  try {
    LoadGaitFromString(yaml, "test.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("feedback.load_stance_from"), std::string::npos)
        << e.what();
  }
}

TEST(LoadFeedback, GaitFileRejectsAHindStanceWindowThatEndsBeforeItStarts) {
  // The shipped hybrid with its hind window starting at 90 % of the stance.
  std::ifstream in(GaitFilePath("hybrid"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string yaml = std::regex_replace(
      text.str(), std::regex("load_stance_from_hind: [0-9.]+"), "load_stance_from_hind: 0.9");
  ASSERT_NE(yaml, text.str());
  try {
    LoadGaitFromString(yaml, "test.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("feedback.load_stance_from_hind"), std::string::npos)
        << e.what();
  }
}

TEST(LoadFeedback, GaitFileWithoutAHindWindowGivesTheHindLegsTheFrontWindow) {
  const Gait g = LoadGait(GaitFilePath("trot"));
  EXPECT_EQ(g.load_feedback.stance_from_hind, g.load_feedback.stance_from);
  EXPECT_EQ(g.load_feedback.stance_to_hind, g.load_feedback.stance_to);
}

}  // namespace
}  // namespace legwheel::gaits
