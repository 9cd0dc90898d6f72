// The rim-on-edge stair climb (climb.yaml): upper rims on the nosings; and how the climbs
// refuse stairs outside their measured range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "gait_test_util.hpp"
#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/gaits/gait_plan.hpp"
#include "legwheel/rim.hpp"

namespace legwheel::gaits {
namespace {

using test::Robot;

GaitPlan ClimbPlan(double rise, double run, const char* gait = "climb_toe") {
  GaitOptions opt;
  opt.stair_height_m = rise;
  opt.stair_depth_m = run;
  return MakeGaitPlan(Robot(), LoadGait(GaitFilePath(gait), opt));
}

// On the default stair every upper-rim stance of the plan rests on a nosing, and every leg
// rests an upper rim on at least two of the three nosings (else its toe steps up).
TEST(ClimbRim, UpperRimStancesRestOnNosings) {
  const GaitPlan plan = MakeGaitPlan(Robot(), LoadGait(GaitFilePath("climb")));
  const StairGeometry& st = plan.gait.stairs;
  long stance = 0, upper = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SCOPED_TRACE(kLegNames[leg]);
    std::set<int> nosings;
    for (size_t k = 0; k < plan.timeline[leg].size(); ++k) {
      const LegSample& s = plan.timeline[leg][k];
      const bool up = s.stance && (s.contact_segment == RimSegment::kUpperL ||
                                   s.contact_segment == RimSegment::kUpperR);
      stance += s.stance;
      upper += up;
      if (!up) continue;
      const auto& b = plan.body_timeline[k];
      const Vec2 hip = Vec2(b[0], b[1]) +
                       RotBeta(b[2]) * Vec2(Robot().p_BoH_B[leg].x(), Robot().p_BoH_B[leg].z());
      const Vec2 p_W = hip + RotBeta(b[2]) * s.p_HoC_H;
      const int step = static_cast<int>(std::lround(p_W.y() / st.rise_m));
      ASSERT_NEAR(p_W.y(), step * st.rise_m, 0.015) << "sample " << k;  // on the 1 cm rounding
      ASSERT_NEAR(p_W.x(), st.RiserX(step), 0.015) << "sample " << k;
      nosings.insert(step);
    }
    EXPECT_GE(nosings.size(), 2u);
  }
  const double share = static_cast<double>(upper) / stance;
  std::printf("[ info ] climb: planned upper-rim share of stance samples %.3f\n", share);
  EXPECT_GT(share, 0.09);
}

std::string ErrorOf(double rise, double run, const char* gait = "climb_toe") {
  try {
    ClimbPlan(rise, run, gait);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A stair outside the climb's measured range is refused at start-up, naming the option and
// the range; one inside it plans.
TEST(ClimbRim, StairOutsideMeasuredRangeNamesOptionAndRange) {
  const std::string high = ErrorOf(0.14, 0.30);
  EXPECT_NE(high.find("--stair-height 0.14"), std::string::npos) << high;
  EXPECT_NE(high.find("[0.08, 0.12]"), std::string::npos) << high;
  EXPECT_EQ(ErrorOf(0.10, 0.30), "");
}

// A run the toe climb was not measured on (0.28 pitches it over, 0.40 is out of reach) is
// refused at start-up, naming --stair-depth and the run that works.
TEST(ClimbRim, StairRunOutsideMeasuredRangeNamesOptionAndRange) {
  const std::string deep = ErrorOf(0.12, 0.40);
  EXPECT_NE(deep.find("--stair-depth 0.4"), std::string::npos) << deep;
  EXPECT_NE(deep.find("[0.3, 0.3]"), std::string::npos) << deep;
  const std::string shallow = ErrorOf(0.12, 0.28);
  EXPECT_NE(shallow.find("--stair-depth 0.28"), std::string::npos) << shallow;
}

// The rim-on-edge climb plans the stairs it was measured on (rise 0.11-0.12 m, run 0.25-0.30 m)
// and refuses other rises and runs at start-up, naming the option and the range (its sequence
// stalls at 0.14 / 0.16 m and runs over 0.30 m; 0.10 m falls at some runs).
TEST(ClimbRim, RimClimbPlansItsMeasuredStairAndRefusesOthers) {
  EXPECT_EQ(ErrorOf(0.12, 0.30, "climb"), "");
  EXPECT_EQ(ErrorOf(0.11, 0.28, "climb"), "");
  EXPECT_EQ(ErrorOf(0.12, 0.25, "climb"), "");
  const std::string high = ErrorOf(0.16, 0.30, "climb");
  EXPECT_NE(high.find("--stair-height 0.16"), std::string::npos) << high;
  EXPECT_NE(high.find("[0.11, 0.12]"), std::string::npos) << high;
  const std::string deep = ErrorOf(0.12, 0.40, "climb");
  EXPECT_NE(deep.find("--stair-depth 0.4"), std::string::npos) << deep;
  EXPECT_NE(deep.find("[0.25, 0.3]"), std::string::npos) << deep;
}

// On a stair steeper than 22 deg (rise 0.12 m, run 0.25 m: 25.6 deg) the rim climb's body
// pitches 22 deg at most, as the toe climb's; on the default stair (21.8 deg) it follows it.
TEST(ClimbRim, BodyPitchesAtMost22DegreesOnASteeperStair) {
  auto max_pitch = [](const GaitPlan& plan) {
    double m = 0.0;
    for (const auto& b : plan.body_timeline) m = std::max(m, std::abs(b[2]));
    return m * 180.0 / M_PI;
  };
  const double steep = max_pitch(ClimbPlan(0.12, 0.25, "climb"));
  EXPECT_LE(steep, 22.0 + 1e-6);
  EXPECT_GT(steep, 21.0);
  EXPECT_GT(max_pitch(ClimbPlan(0.12, 0.30, "climb")), 21.0);
}

// The stop-and-shift sequence starts where the robot is spawned (COM at x = 0) and swings one
// leg at a time: at every planning sample at least three legs are in stance.
TEST(ClimbRim, OneLegSwingsAtATimeFromTheSpawnedPose) {
  const GaitPlan plan = MakeGaitPlan(Robot(), LoadGait(GaitFilePath("climb")));
  EXPECT_NEAR(plan.body_timeline[0][0], 0.0, 1e-9);
  for (size_t k = 0; k < plan.body_timeline.size(); ++k) {
    int stance = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) stance += plan.timeline[leg][k].stance;
    ASSERT_GE(stance, 3) << "sample " << k;
  }
}

}  // namespace
}  // namespace legwheel::gaits
