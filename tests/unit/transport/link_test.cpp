// SimBridge <-> EstimatorLink in one process over real Cyclone DDS (loopback, own domain):
// lockstep answers, latency statistics, robot-id filter, seq gaps, rejected samples.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "dds_test_env.hpp"
#include "echo_estimator.hpp"
#include "legwheel/transport/endpoints.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/participant.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

class LinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::UseLoopbackDds();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    options_.domain_id = test::UniqueDomainId(100 + static_cast<uint32_t>(info->line()) % 97);
    options_.ns = std::string("unit_link_") + info->name();  // no cross-talk between tests
    options_.robot_id = 2;
  }
  TransportOptions options_;
};

TEST_F(LinkTest, LockstepEverySampleAnsweredWithLatency) {
  SimBridge bridge(options_);
  test::EchoEstimator estimator(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(5.0)) << bridge.DescribeLink();
  const int kSamples = 300;
  for (int k = 0; k < kSamples; ++k) {
    const SensorSample s = test::MakeSample(k, 77);  // robot id is overwritten by the bridge
    ASSERT_TRUE(bridge.Publish(s, test::MakeTruth(k)));
    ContactEstimate e;
    ASSERT_TRUE(bridge.WaitForEstimate(k, 2.0, &e)) << "seq " << k << ": " << bridge.DescribeLink();
    ContactEstimate expected = test::EchoEstimator::Answer(s);
    expected.robot_id = options_.robot_id;
    test::ExpectEqual(expected, e);
  }
  const LatencySummary lat = bridge.LatencyStats();
  EXPECT_EQ(lat.count, static_cast<uint64_t>(kSamples));
  EXPECT_GT(lat.p50_us, 0.0);
  EXPECT_LE(lat.p50_us, lat.p99_us);
  EXPECT_LE(lat.p99_us, lat.max_us);
  EXPECT_EQ(bridge.ComputeTimeStats().count, static_cast<uint64_t>(kSamples));
  EXPECT_NEAR(bridge.ComputeTimeStats().p50_us, 12.5, 0.5);
  EXPECT_EQ(bridge.counters().samples_published, static_cast<uint64_t>(kSamples));
  EXPECT_EQ(estimator.counters().seq_gaps, 0u);
  EXPECT_EQ(estimator.counters().samples_accepted, static_cast<uint64_t>(kSamples));
  std::printf("in-process lockstep e2e latency us: p50 %.1f p99 %.1f max %.1f\n", lat.p50_us,
              lat.p99_us, lat.max_us);
}

TEST_F(LinkTest, WaitWithoutEstimatorTimesOutAndSaysWhy) {
  SimBridge bridge(options_);
  EXPECT_FALSE(bridge.WaitForEstimator(0.2));
  ASSERT_TRUE(bridge.Publish(test::MakeSample(0), test::MakeTruth(0)));
  ContactEstimate e;
  EXPECT_FALSE(bridge.WaitForEstimate(0, 0.2, &e));
  EXPECT_EQ(bridge.counters().wait_timeouts, 1u);
  const std::string why = bridge.DescribeLink();
  EXPECT_NE(
      why.find("rt/unit_link_WaitWithoutEstimatorTimesOutAndSaysWhy/sensor_sample has 0 reader(s)"),
      std::string::npos)
      << why;
}

TEST_F(LinkTest, OtherRobotIdsAreIgnoredAndCounted) {
  SimBridge bridge(options_);
  test::EchoEstimator estimator(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  // A second robot's sensor publisher on the same topic.
  Participant intruder(options_);
  Writer<SensorSample> foreign(intruder, intruder.TopicName(topic::kSensorSample),
                               qos::kSensorSample);
  for (int i = 0; i < 200 && foreign.MatchedReaders() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(foreign.Write(test::MakeSample(1000 + k, 9)));
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(bridge.Publish(test::MakeSample(k), test::MakeTruth(k)));
    ContactEstimate e;
    ASSERT_TRUE(bridge.WaitForEstimate(k, 2.0, &e)) << bridge.DescribeLink();
  }
  EXPECT_EQ(estimator.counters().samples_foreign, 5u);
  EXPECT_EQ(estimator.counters().seq_gaps, 0u);
  EXPECT_EQ(estimator.counters().samples_accepted, 20u);
}

TEST_F(LinkTest, SeqGapIsReportedAndCounted) {
  SimBridge bridge(options_);
  test::EchoEstimator estimator(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  const uint64_t seqs[] = {0, 1, 2, 3, 13, 14, 15, 0};  // forward gap of 9, then a restart
  for (uint64_t k : seqs) {
    ASSERT_TRUE(bridge.Publish(test::MakeSample(k), test::MakeTruth(k)));
    ContactEstimate e;
    ASSERT_TRUE(bridge.WaitForEstimate(k, 2.0, &e)) << bridge.DescribeLink();
  }
  EXPECT_EQ(estimator.counters().seq_gaps, 2u);
  EXPECT_EQ(estimator.gaps_seen(), 2);
  EXPECT_EQ(estimator.counters().samples_missing, 9u);
}

TEST_F(LinkTest, BadSamplesAreRejectedAnsweredAndTheLinkKeepsRunning) {
  SimBridge bridge(options_);
  test::EchoEstimator estimator(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  for (uint64_t k = 0; k < 30; ++k) {
    SensorSample s = test::MakeSample(k);
    if (k % 3 == 1) s.motor_torque_nm[k % 8] = std::numeric_limits<double>::quiet_NaN();
    if (k % 3 == 2) s.gyro_B[0] = 1e6;
    ASSERT_TRUE(bridge.Publish(s, test::MakeTruth(k)));
    ContactEstimate e;
    ASSERT_TRUE(bridge.WaitForEstimate(k, 2.0, &e)) << bridge.DescribeLink();
    EXPECT_EQ((e.status & kEstimateBadInput) != 0, k % 3 != 0) << k;
    if (k % 3 != 0) {
      EXPECT_EQ(e.legs[0].state, ContactState::kInvalid);
    }
  }
  EXPECT_EQ(estimator.counters().samples_rejected, 20u);
  EXPECT_EQ(estimator.counters().samples_accepted, 10u);
  EXPECT_EQ(estimator.counters().seq_gaps, 0u);  // a rejected sample is not a gap
  EXPECT_EQ(bridge.counters().estimates_bad_input, 20u);
}

TEST_F(LinkTest, PollEstimatesDrainsWithoutWaiting) {
  SimBridge bridge(options_);
  test::EchoEstimator estimator(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  for (uint64_t k = 0; k < 50; ++k) {  // 1 kHz, as in realtime mode
    ASSERT_TRUE(bridge.Publish(test::MakeSample(k), test::MakeTruth(k)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ContactEstimate got[64];
  int total = 0;
  uint64_t next = 0;
  for (int i = 0; i < 200 && total < 50; ++i) {
    const int n = bridge.PollEstimates(got, 64);
    for (int j = 0; j < n; ++j) EXPECT_EQ(got[j].seq, next++);
    total += n;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(total, 50);
  EXPECT_EQ(bridge.LatencyStats().count, 50u);
}

}  // namespace
}  // namespace legwheel::transport
