// Measured working ranges in the gait files (section limits:): options outside them are
// refused at load, naming the option and the range.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/gaits/gait.hpp"

namespace legwheel::gaits {
namespace {

std::string ErrorOf(const std::string& gait, const GaitOptions& opt) {
  try {
    LoadGait(GaitFilePath(gait), opt);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The trot at 0.27 m stand height (measured: half the commanded speed) is refused; 0.25 loads.
TEST(GaitLimits, StandHeightOutsideMeasuredRangeRefusedNamingOptionAndRange) {
  GaitOptions opt;
  opt.stand_height_m = 0.27;
  const std::string e = ErrorOf("trot", opt);
  EXPECT_NE(e.find("--stand-height 0.27"), std::string::npos) << e;
  EXPECT_NE(e.find("[0.22, 0.25]"), std::string::npos) << e;
  opt.stand_height_m = 0.25;
  EXPECT_EQ(ErrorOf("trot", opt), "");
}

// Every shipped legged gait states its stand- and swing-height ranges, and its own values lie
// inside them.
TEST(GaitLimits, LeggedGaitsStateRangesContainingTheirOwnValues) {
  for (const char* name : {"walk", "trot", "hybrid"}) {
    SCOPED_TRACE(name);
    const Gait g = LoadGait(GaitFilePath(name));
    const GaitLimits unstated;  // a range not stated in the file is the key's whole range
    ASSERT_NE(g.limits.stand_height_m, unstated.stand_height_m);
    ASSERT_NE(g.limits.swing_height_m, unstated.swing_height_m);
    EXPECT_GE(g.stand_height_m, g.limits.stand_height_m[0]);
    EXPECT_LE(g.stand_height_m, g.limits.stand_height_m[1]);
    EXPECT_GE(g.swing_height_m, g.limits.swing_height_m[0]);
    EXPECT_LE(g.swing_height_m, g.limits.swing_height_m[1]);
  }
}

}  // namespace
}  // namespace legwheel::gaits
