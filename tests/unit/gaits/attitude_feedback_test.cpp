// The gaits' attitude feedback: signs of the attitude, the fore-aft shift on a pitched body, its
// dead band and bound, no change with the gain at 0, and the heading hold.
#include "legwheel/gaits/attitude_feedback.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_util.hpp"
#include "legwheel/attitude.hpp"
#include "legwheel/gaits/gait_plan.hpp"

namespace legwheel::gaits {
namespace {

using test::Robot;

// Sensor sample whose attitude is a rotation by angle_rad about the body axis (ax, ay, az).
SensorSample Tilted(double angle_rad, double ax, double ay, double az) {
  SensorSample s;
  const double c = std::cos(0.5 * angle_rad), sn = std::sin(0.5 * angle_rad);
  s.q_WB = {c, sn * ax, sn * ay, sn * az};
  return s;
}

Gait TrotWith(double foothold_gain, double deadband_rad = 0.0) {
  Gait g = LoadGait(GaitFilePath("trot"));
  g.feedback.foothold_pitch_gain = foothold_gain;
  g.feedback.pitch_deadband_rad = deadband_rad;
  g.feedback.filter_s = 0.1;
  g.feedback.max_shift_m = 0.08;
  return g;
}

Vec2 ToeOf(const LegAngles& a) { return ComputeSegmentPose(Robot(), RimSegment::kToe, a).p_HoC_H; }

// Runs the loop for 2 s (20 filter time constants) at a constant attitude.
void Hold(AttitudeFeedbackLoop* loop, const SensorSample& s) {
  for (int k = 0; k <= 2000; ++k) loop->Update(1e-3 * k, s);
}

TEST(AttitudeFeedback, NoseDownIsPositivePitchAndLeftUpIsPositiveRoll) {
  double roll, pitch;
  RollPitchOf(Tilted(0.1, 0, 1, 0).q_WB, &roll, &pitch);
  EXPECT_NEAR(pitch, 0.1, 1e-12);
  EXPECT_NEAR(roll, 0.0, 1e-12);
  RollPitchOf(Tilted(0.1, 1, 0, 0).q_WB, &roll, &pitch);
  EXPECT_NEAR(roll, 0.1, 1e-12);
  EXPECT_NEAR(pitch, 0.0, 1e-12);
}

TEST(AttitudeFeedback, TurnedLeftIsPositiveYawUnderPitch) {
  // Yaw 0.3 rad about z, then pitch 0.1 rad about y (Z-Y-X): q = q_z(0.3) q_y(0.1).
  const double cz = std::cos(0.15), sz = std::sin(0.15), cy = std::cos(0.05), sy = std::sin(0.05);
  const std::array<double, 4> q = {cz * cy, -sz * sy, cz * sy, sz * cy};
  EXPECT_NEAR(YawOf(q), 0.3, 1e-12);
  double roll, pitch;
  RollPitchOf(q, &roll, &pitch);
  EXPECT_NEAR(pitch, 0.1, 1e-12);
  EXPECT_NEAR(roll, 0.0, 1e-12);
}

TEST(AttitudeFeedback, NoseUpMovesEveryToeBackByHeightTimesTanPitch) {
  const Gait g = TrotWith(1.0);
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  const double pitch = -8.0 * M_PI / 180.0;  // nose up: an uphill slope
  Hold(&loop, Tilted(pitch, 0, 1, 0));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles planned = plan.neutral[leg];
    const Vec2 d = ToeOf(loop.Adjust(leg, planned)) - ToeOf(planned);
    EXPECT_NEAR(d.x(), g.stand_height_m * std::tan(pitch), 1e-6) << kLegNames[leg];
    EXPECT_NEAR(d.y(), 0.0, 1e-6) << kLegNames[leg];
  }
}

TEST(AttitudeFeedback, ShiftIsBoundedByMaxShift) {
  Gait g = TrotWith(1.0);
  g.feedback.max_shift_m = 0.01;
  AttitudeFeedbackLoop loop(Robot(), g);
  Hold(&loop, Tilted(0.3, 0, 1, 0));
  EXPECT_DOUBLE_EQ(loop.ToeShiftXM(), 0.01);
}

TEST(AttitudeFeedback, PitchInsideTheDeadBandLeavesThePlanAndBeyondItCounts) {
  const double db = 2.0 * M_PI / 180.0;
  const Gait g = TrotWith(1.0, db);
  AttitudeFeedbackLoop loop(Robot(), g);
  Hold(&loop, Tilted(0.9 * db, 0, 1, 0));
  EXPECT_EQ(loop.ToeShiftXM(), 0.0);
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  const LegAngles planned = PlannedLegAngles(plan, kLF, 2.5);
  EXPECT_EQ(loop.Adjust(kLF, planned).beta_rad, planned.beta_rad);
  Hold(&loop, Tilted(-3.0 * db, 0, 1, 0));
  EXPECT_NEAR(loop.ToeShiftXM(), g.stand_height_m * std::tan(-2.0 * db), 1e-6);
}

// The trot with the heading hold alone (no lean shift): gain 2 per rad beyond 3 deg, filter
// 0.1 s, scale at most 0.3.
Gait TrotWithHeadingHold() {
  Gait g = TrotWith(0.0);
  g.feedback.heading_gain = 2.0;
  g.feedback.heading_deadband_rad = 3.0 * M_PI / 180.0;
  g.feedback.heading_filter_s = 0.1;
  g.feedback.heading_max_scale = 0.3;
  return g;
}

// Starts the loop at yaw 0, then holds yaw_rad for 2 s (20 filter time constants).
void TurnTo(AttitudeFeedbackLoop* loop, double yaw_rad) {
  loop->Update(0.0, Tilted(0.0, 0, 0, 1));
  for (int k = 1; k <= 2000; ++k) loop->Update(1e-3 * k, Tilted(yaw_rad, 0, 0, 1));
}

TEST(AttitudeFeedback, TurnedRightTheRightLegsStrideLongerAndTheLeftLegsShorter) {
  const Gait g = TrotWithHeadingHold();
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  const double yaw = -0.2, db = g.feedback.heading_deadband_rad;
  TurnTo(&loop, yaw);
  const double k = g.feedback.heading_gain * (-yaw - db);
  // A toe ahead of the hip (early stance) moves further ahead on the right, back on the left.
  const double t = 3.0 + 0.05 * g.period_s;  // LF and RH at phase 0.05 (RF, LH 0.25 s later)
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegAngles planned =
        PlannedLegAngles(plan, leg, t + (leg == kRF || leg == kLH ? 0.25 : 0));
    const Vec2 toe = ToeOf(planned);
    ASSERT_GT(toe.x(), 0.02) << kLegNames[leg];
    const double want = (leg == kRF || leg == kRH ? k : -k) * (toe.x() - g.foot_x_m);
    EXPECT_NEAR(loop.StrideScaleDelta(leg), leg == kRF || leg == kRH ? k : -k, 1e-4);
    EXPECT_NEAR(ToeOf(loop.Adjust(leg, planned)).x() - toe.x(), want, 1e-4) << kLegNames[leg];
  }
}

TEST(AttitudeFeedback, HeadingHoldIsBoundedByMaxScale) {
  const Gait g = TrotWithHeadingHold();
  AttitudeFeedbackLoop loop(Robot(), g);
  TurnTo(&loop, 0.5);
  EXPECT_DOUBLE_EQ(loop.StrideScaleDelta(kLF), g.feedback.heading_max_scale);
  EXPECT_DOUBLE_EQ(loop.StrideScaleDelta(kRF), -g.feedback.heading_max_scale);
}

TEST(AttitudeFeedback, YawInsideTheHeadingDeadBandLeavesThePlan) {
  const Gait g = TrotWithHeadingHold();
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  TurnTo(&loop, -0.9 * g.feedback.heading_deadband_rad);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_EQ(loop.StrideScaleDelta(leg), 0.0);
    const LegAngles planned = PlannedLegAngles(plan, leg, 0.3);
    const LegAngles got = loop.Adjust(leg, planned);
    EXPECT_EQ(got.theta_rad, planned.theta_rad);
    EXPECT_EQ(got.beta_rad, planned.beta_rad);
  }
}

TEST(AttitudeFeedback, ZeroGainLeavesThePlanUnchanged) {
  const Gait g = TrotWith(0.0);
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  Hold(&loop, Tilted(0.2, 0.6, 0.8, 0.0));
  const LegAngles planned = PlannedLegAngles(plan, kRF, 3.1);
  const LegAngles a = loop.Adjust(kRF, planned);
  EXPECT_EQ(a.theta_rad, planned.theta_rad);
  EXPECT_EQ(a.beta_rad, planned.beta_rad);
}

TEST(AttitudeFeedback, LowerRimCentreFollowsTheShift) {
  Gait g = LoadGait(GaitFilePath("hybrid"));
  g.feedback.foothold_pitch_gain = 1.0;
  g.feedback.pitch_deadband_rad = 0.0;
  g.feedback.filter_s = 0.1;
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  const double pitch = 0.1;
  Hold(&loop, Tilted(pitch, 0, 1, 0));
  const RimSegment seg = StanceSegment(g, kLF);
  const LegAngles planned = plan.neutral[kLF];
  const Vec2 d = ComputeSegmentPose(Robot(), seg, loop.Adjust(kLF, planned)).p_HoC_H -
                 ComputeSegmentPose(Robot(), seg, planned).p_HoC_H;
  EXPECT_NEAR(d.x(), g.stand_height_m * std::tan(pitch), 1e-6);
  EXPECT_NEAR(d.y(), 0.0, 1e-6);
}

// The hybrid with the full uphill shift (8 deg nose up), min_rim_clearance_m as given.
Gait HybridUphill(double min_clearance_m) {
  Gait g = LoadGait(GaitFilePath("hybrid"));
  g.feedback.foothold_pitch_gain = 1.5;
  g.feedback.pitch_deadband_rad = 0.0;
  g.feedback.filter_s = 0.1;
  g.feedback.max_shift_m = 0.04;
  g.feedback.min_rim_clearance_m = min_clearance_m;
  return g;
}

// Smallest over one period of (adjusted clearance - min(c, planned clearance)) for `leg`.
double WorstClearanceMargin(const Gait& g, int leg, double c) {
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  Hold(&loop, Tilted(-8.0 * M_PI / 180.0, 0, 1, 0));
  const RimSegment seg = StanceSegment(g, leg);
  double worst = 1.0;
  for (int k = 0; k < 400; ++k) {
    const double t = 2.0 + k * g.period_s / 400.0;
    const LegAngles planned = PlannedLegAngles(plan, leg, t);
    const double need = std::min(c, UpperRimClearanceM(Robot(), seg, planned));
    worst = std::min(worst, UpperRimClearanceM(Robot(), seg, loop.Adjust(leg, planned)) - need);
  }
  return worst;
}

TEST(AttitudeFeedback, UphillShiftWithoutTheClearanceBoundBringsTheFrontUpperRimDown) {
  EXPECT_LT(WorstClearanceMargin(HybridUphill(0.0), kLF, 0.01), -0.002);
}

TEST(AttitudeFeedback, ClearanceBoundKeepsTheUpperRimAboveTheLowerRim) {
  for (int leg = 0; leg < kNumLegs; ++leg)
    EXPECT_GE(WorstClearanceMargin(HybridUphill(0.01), leg, 0.01), 0.0) << kLegNames[leg];
}

TEST(AttitudeFeedback, ClearanceBoundKeepsTheFullShiftWhereTheRimIsClear) {
  // Hind legs uphill: moving their rim centres back closes them, the upper rim stays clear.
  const Gait g = HybridUphill(0.01);
  const GaitPlan plan = MakeGaitPlan(Robot(), g);
  AttitudeFeedbackLoop loop(Robot(), g);
  Hold(&loop, Tilted(-8.0 * M_PI / 180.0, 0, 1, 0));
  const RimSegment seg = StanceSegment(g, kLH);
  const LegAngles planned = plan.neutral[kLH];
  ASSERT_GT(UpperRimClearanceM(Robot(), seg, planned), 0.01);
  const Vec2 d = ComputeSegmentPose(Robot(), seg, loop.Adjust(kLH, planned)).p_HoC_H -
                 ComputeSegmentPose(Robot(), seg, planned).p_HoC_H;
  EXPECT_NEAR(d.x(), loop.ToeShiftXM(), 1e-6);
}

}  // namespace
}  // namespace legwheel::gaits
