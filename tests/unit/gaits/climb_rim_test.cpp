// The rim-on-edge stair climb (climb_rim.yaml): upper rims on the nosings; and how the climbs
// refuse stairs outside their measured range.
#include <gtest/gtest.h>

#include <fstream>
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

GaitPlan ClimbPlan(double rise, double run, const char* gait = "climb") {
  GaitOptions opt;
  opt.stair_height_m = rise;
  opt.stair_depth_m = run;
  return MakeGaitPlan(Robot(), LoadGait(GaitFilePath(gait), opt));
}

// Every leg lays an upper rim on every nosing once, at the nosing, on the default stair.
TEST(ClimbRim, EveryLegRestsAnUpperRimOnEveryNosing) {
  const GaitPlan plan = MakeGaitPlan(Robot(), LoadGait(GaitFilePath("climb_rim")));
  const StairGeometry& st = plan.gait.stairs;
  long stance = 0, upper = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SCOPED_TRACE(kLegNames[leg]);
    std::vector<int> edges;
    bool prev_upper = false;
    for (size_t k = 0; k < plan.timeline[leg].size(); ++k) {
      const LegSample& s = plan.timeline[leg][k];
      const bool up = s.stance && (s.contact_segment == RimSegment::kUpperL ||
                                   s.contact_segment == RimSegment::kUpperR);
      stance += s.stance;
      upper += up;
      if (up && !prev_upper) {
        // Which nosing: the body's hip height says little; the rim point's world height does.
        const auto& b = plan.body_timeline[k];
        const Vec2 hip = Vec2(b[0], b[1]) +
                         RotBeta(b[2]) * Vec2(Robot().p_BoH_B[leg].x(), Robot().p_BoH_B[leg].z());
        const Vec2 p_W = hip + RotBeta(b[2]) * s.p_HoC_H;
        const int step = static_cast<int>(std::lround(p_W.y() / st.rise_m));
        EXPECT_NEAR(p_W.y(), step * st.rise_m, 0.01);
        EXPECT_NEAR(p_W.x(), st.RiserX(step), 0.01);
        edges.push_back(step);
      }
      prev_upper = up;
    }
    EXPECT_EQ(edges, (std::vector<int>{1, 2, 3}));
  }
  const double share = static_cast<double>(upper) / stance;
  std::printf("[ info ] climb_rim: planned upper-rim share of stance samples %.3f\n", share);
  EXPECT_GT(share, 0.1);
}

std::string ErrorOf(double rise, double run, const char* gait = "climb") {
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

// The rim-on-edge climb plans every rise of its stated range (up to 0.16 m) and refuses a lower
// one, where no upper rim rests on a nosing, naming the option and the range.
TEST(ClimbRim, RimClimbPlansRisesUpTo16cmAndRefusesLowerOnes) {
  for (double rise : {0.14, 0.16}) {
    EXPECT_EQ(ErrorOf(rise, 0.30, "climb_rim"), "") << rise;
  }
  const std::string low = ErrorOf(0.10, 0.30, "climb_rim");
  EXPECT_NE(low.find("--stair-height 0.1"), std::string::npos) << low;
  EXPECT_NE(low.find("[0.12, 0.16]"), std::string::npos) << low;
}

// The planned body starts at x = 0, where the simulator spawns the robot, also when the COM
// margin shifts the body back before the first swing (4 cm with a 2 cm margin): a shift left
// at t = 0 would offset every foothold against the stair.
TEST(ClimbRim, PlanStartsWhereTheRobotIsSpawned) {
  std::ifstream in(GaitFilePath("climb_rim"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "com_margin_m: 0.0 ";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "com_margin_m: 0.02");
  const GaitPlan plan = MakeGaitPlan(Robot(), LoadGaitFromString(yaml, "climb_rim, margin 0.02"));
  EXPECT_NEAR(plan.body_timeline[0][0], 0.0, 1e-9);
  // The shift is still there before the first swing (LF lifts off at 0.3 s).
  const size_t k = static_cast<size_t>(0.3 / plan.timeline_dt_s);
  EXPECT_LT(plan.body_timeline[k][0], -0.02);
}

}  // namespace
}  // namespace legwheel::gaits
