// ValidateSample (the validator shared with the estimator), RateLimiter and the latency
// histogram.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "legwheel/transport/latency_stats.hpp"
#include "legwheel/transport/sample_validation.hpp"
#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

TEST(ValidateSample, PlausibleSampleIsAccepted) {
  EXPECT_TRUE(ValidateSample(test::MakeSample(3), SampleLimits{}).ok);
}

TEST(ValidateSample, NamesTheFirstBadField) {
  SensorSample s = test::MakeSample(3);
  s.motor_torque_nm[5] = std::numeric_limits<double>::quiet_NaN();
  SampleCheck c = ValidateSample(s, SampleLimits{});
  EXPECT_FALSE(c.ok);
  EXPECT_STREQ(c.field, "motor_torque_nm");
  EXPECT_EQ(c.index, 5);
  EXPECT_STREQ(c.reason, "not finite");

  s = test::MakeSample(3);
  s.gyro_B[2] = std::numeric_limits<double>::infinity();
  c = ValidateSample(s, SampleLimits{});
  EXPECT_STREQ(c.field, "gyro_B");
  EXPECT_STREQ(c.reason, "not finite");

  s = test::MakeSample(3);
  s.accel_B[0] = -500.0;
  c = ValidateSample(s, SampleLimits{});
  EXPECT_STREQ(c.field, "accel_B");
  EXPECT_STREQ(c.reason, "out of range");
  EXPECT_EQ(c.value, -500.0);

  s = test::MakeSample(3);
  s.q_WB = {0.5, 0.0, 0.0, 0.0};
  c = ValidateSample(s, SampleLimits{});
  EXPECT_STREQ(c.field, "q_WB");

  s = test::MakeSample(3);
  s.stamp_s = -1.0;
  EXPECT_STREQ(ValidateSample(s, SampleLimits{}).field, "stamp_s");
}

TEST(ValidateSample, LimitsAreConfigurable) {
  SensorSample s = test::MakeSample(3);
  s.motor_torque_nm[0] = 60.0;
  SampleLimits limits;
  EXPECT_TRUE(ValidateSample(s, limits).ok);
  limits.max_abs_torque_nm = 35.0;
  EXPECT_FALSE(ValidateSample(s, limits).ok);
}

TEST(ValidateSample, QuaternionNormBeyondTenPercentIsRejected) {
  SensorSample s = test::MakeSample(3);
  for (double& v : s.q_WB) v *= 1.05;
  EXPECT_TRUE(ValidateSample(s, SampleLimits{}).ok);
  for (double scale : {0.85, 1.15}) {
    s = test::MakeSample(3);
    for (double& v : s.q_WB) v *= scale;
    const SampleCheck c = ValidateSample(s, SampleLimits{});
    EXPECT_FALSE(c.ok) << scale;
    EXPECT_STREQ(c.field, "q_WB");
  }
}

// In wheel mode both motors of a leg turn on: large equal angles are plausible.
TEST(ValidateSample, WheelModeMotorAnglesOfManyTurnsAreAccepted) {
  SensorSample s = test::MakeSample(3);
  for (double& v : s.motor_angle_rad) v = -500.0;
  EXPECT_TRUE(ValidateSample(s, SampleLimits{}).ok);
}

TEST(ValidateSample, LegAngleOutsideTheThetaRangeIsRejected) {
  SensorSample s = test::MakeSample(3);
  SampleLimits limits;
  EXPECT_TRUE(ValidateSample(s, limits).ok);  // default: any theta
  limits.theta0_rad = 0.3;
  limits.theta_min_rad = 0.2;
  limits.theta_max_rad = 2.9;
  EXPECT_TRUE(ValidateSample(s, limits).ok);
  s.motor_angle_rad[6] = s.motor_angle_rad[7] + 2.0 * (3.0 - 0.3);  // leg 3: theta = 3 rad
  const SampleCheck c = ValidateSample(s, limits);
  EXPECT_FALSE(c.ok);
  EXPECT_STREQ(c.field, "theta");
  EXPECT_EQ(c.index, 3);
  EXPECT_NEAR(c.value, 3.0, 1e-12);
}

TEST(RateLimiter, LetsOneThroughPerPeriodAndCountsTheRest) {
  RateLimiter limiter(1.0);
  const auto t0 = std::chrono::steady_clock::now();
  uint64_t suppressed = 99;
  EXPECT_TRUE(limiter.Allow(t0, &suppressed));
  EXPECT_EQ(suppressed, 0u);
  for (int i = 1; i <= 10; ++i)
    EXPECT_FALSE(limiter.Allow(t0 + std::chrono::milliseconds(i), &suppressed));
  EXPECT_TRUE(limiter.Allow(t0 + std::chrono::milliseconds(1001), &suppressed));
  EXPECT_EQ(suppressed, 10u);
}

TEST(LatencyHistogram, PercentilesToTheBinWidth) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.Add(static_cast<double>(i));  // 1..1000 us
  const LatencySummary s = h.Summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_NEAR(s.p50_us, 500.0, LatencyHistogram::kBinUs + 1e-9);
  EXPECT_NEAR(s.p99_us, 990.0, LatencyHistogram::kBinUs + 1e-9);
  EXPECT_EQ(s.max_us, 1000.0);
  EXPECT_NEAR(s.mean_us, 500.5, 1e-9);
  h.Add(1e6);  // 1 s: overflow bin, still the max
  EXPECT_EQ(h.Summary().max_us, 1e6);
  h.Clear();
  EXPECT_EQ(h.Summary().count, 0u);
  const std::string json = LatencyJson(s);
  EXPECT_NE(json.find("\"p99\": 990.5"), std::string::npos) << json;
}

}  // namespace
}  // namespace legwheel::transport
