// How the link degrades, over real Cyclone DDS on loopback: a stale backlog is dropped and
// counted, a small one stepped but only its newest answered, a short gap handed on for
// bridging, a late estimate marked stale, a resent sample answered once, and the start
// handshake of a realtime loop loses no sample even when the estimator comes late.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds_test_env.hpp"
#include "echo_estimator.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/gap_bridge.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "legwheel/transport/sim_loop.hpp"
#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

using std::chrono::milliseconds;

class DegradationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::UseLoopbackDds();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    options_.domain_id = test::UniqueDomainId(300 + static_cast<uint32_t>(info->line()) % 97);
    options_.ns = std::string("unit_degrade_") + info->name();
  }
  // Publishes seqs [from, to) about 0.2 ms apart and lets them arrive.
  static void PublishRange(SimBridge* bridge, uint64_t from, uint64_t to) {
    for (uint64_t k = from; k < to; ++k) {
      ASSERT_TRUE(bridge->Publish(test::MakeSample(k), test::MakeTruth(k)));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::this_thread::sleep_for(milliseconds(200));
  }
  // A simulator side and an estimator link (default options), connected.
  void Connect() {
    bridge_ = std::make_unique<SimBridge>(options_);
    link_ = std::make_unique<EstimatorLink>(options_, SampleLimits{});
    ASSERT_TRUE(bridge_->WaitForEstimator(5.0));
  }
  TransportOptions options_;
  std::unique_ptr<SimBridge> bridge_;
  std::unique_ptr<EstimatorLink> link_;
};

TEST_F(DegradationTest, StaleBacklogIsDroppedAndTheNewestHandedOnWithReset) {
  Connect();  // backlog_max_samples 20, bridge_max_samples 5
  SensorSample s;
  SampleInfo info;
  PublishRange(bridge_.get(), 0, 1);
  ASSERT_EQ(link_->NextSample(2.0, &s, &info), SampleEvent::kSample);
  PublishRange(bridge_.get(), 1, 61);  // 60 samples queue up while "the estimator is stopped"
  EXPECT_EQ(link_->NextSample(2.0, &s, &info), SampleEvent::kGap);
  EXPECT_EQ(s.seq, 60u);
  EXPECT_EQ(info.missing, 59u);
  EXPECT_FALSE(info.superseded);
  EXPECT_EQ(link_->counters().backlog_drops, 1u);
  // 60 queued, 59 dropped (were the reader to keep fewer, the ones it overwrote count too).
  EXPECT_EQ(link_->counters().samples_dropped, 59u);
  EXPECT_EQ(link_->NextSample(0.05, &s, &info), SampleEvent::kTimeout);
}

TEST_F(DegradationTest, SmallBacklogIsSteppedButOnlyItsNewestAnswered) {
  Connect();  // backlog_max_samples 20, bridge_max_samples 5
  SensorSample s;
  SampleInfo info;
  PublishRange(bridge_.get(), 0, 1);
  ASSERT_EQ(link_->NextSample(2.0, &s, &info), SampleEvent::kSample);
  PublishRange(bridge_.get(), 1, 6);
  for (uint64_t k = 1; k < 6; ++k) {
    ASSERT_EQ(link_->NextSample(2.0, &s, &info), SampleEvent::kSample) << k;
    EXPECT_EQ(s.seq, k);
    EXPECT_EQ(info.missing, 0u);
    EXPECT_EQ(info.superseded, k < 5) << k;
  }
  EXPECT_EQ(link_->counters().samples_superseded, 4u);
  EXPECT_EQ(link_->counters().samples_dropped, 0u);
}

TEST_F(DegradationTest, ShortGapIsHandedOnForBridgingLongGapResets) {
  Connect();  // backlog_max_samples 20, bridge_max_samples 5
  SensorSample s;
  SampleInfo info;
  for (uint64_t k : {0u, 1u, 5u, 12u}) {  // 3 lost (bridged), then 6 lost (reset)
    ASSERT_TRUE(bridge_->Publish(test::MakeSample(k), test::MakeTruth(k)));
    const SampleEvent ev = link_->NextSample(2.0, &s, &info);
    ASSERT_EQ(s.seq, k);
    if (k == 5) {
      EXPECT_EQ(ev, SampleEvent::kSample);
      EXPECT_EQ(info.missing, 3u);
    } else if (k == 12) {
      EXPECT_EQ(ev, SampleEvent::kGap);
      EXPECT_EQ(info.missing, 6u);
    } else {
      EXPECT_EQ(ev, SampleEvent::kSample);
    }
  }
  EXPECT_EQ(link_->counters().gaps_bridged, 1u);
  EXPECT_EQ(link_->counters().seq_gaps, 1u);
  EXPECT_EQ(link_->counters().samples_missing, 9u);
}

TEST(GapBridge, InterpolatesFieldsAndKeepsTheQuaternionUnit) {
  const SensorSample a = test::MakeSample(10), b = test::MakeSample(14);
  SensorSample m;
  InterpolateSample(a, b, 0.5, &m);
  EXPECT_EQ(m.seq, 12u);
  EXPECT_NEAR(m.stamp_s, 0.5 * (a.stamp_s + b.stamp_s), 1e-12);
  EXPECT_NEAR(m.motor_angle_rad[3], 0.5 * (a.motor_angle_rad[3] + b.motor_angle_rad[3]), 1e-12);
  EXPECT_NEAR(m.motor_torque_nm[5], 0.5 * (a.motor_torque_nm[5] + b.motor_torque_nm[5]), 1e-12);
  double n2 = 0.0;
  for (double q : m.q_WB) n2 += q * q;
  EXPECT_NEAR(n2, 1.0, 1e-12);
  SensorSample flipped = b;  // -q is the same attitude: no detour through the origin
  for (double& q : flipped.q_WB) q = -q;
  SensorSample m2;
  InterpolateSample(a, flipped, 0.5, &m2);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(m2.q_WB[i], m.q_WB[i], 1e-12);
}

TEST_F(DegradationTest, LateEstimateIsMarkedStaleAndCounted) {
  Connect();
  bridge_->SetMaxEstimateAge(0.02);
  SensorSample s;
  ContactEstimate e;
  for (uint64_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(bridge_->Publish(test::MakeSample(k), test::MakeTruth(k)));
    ASSERT_NE(link_->NextSample(2.0, &s), SampleEvent::kTimeout);
    if (k == 1) std::this_thread::sleep_for(milliseconds(40));  // answer 40 ms late
    ASSERT_TRUE(link_->Publish(test::MakeEstimate(s.seq)));
    ASSERT_TRUE(bridge_->WaitForEstimate(k, 2.0, &e));
    EXPECT_EQ((e.status & kEstimateStale) != 0, k == 1) << "seq " << k;
  }
  EXPECT_EQ(bridge_->counters().estimates_stale, 1u);
}

TEST_F(DegradationTest, ResentSampleIsAnsweredAgainAndTheSecondAnswerDropped) {
  Connect();
  SensorSample s;
  ContactEstimate e;
  ASSERT_TRUE(bridge_->Publish(test::MakeSample(0), test::MakeTruth(0)));
  ASSERT_EQ(link_->NextSample(2.0, &s), SampleEvent::kSample);
  ASSERT_TRUE(link_->Publish(test::MakeEstimate(0)));
  ASSERT_TRUE(bridge_->WaitForEstimate(0, 2.0, &e));
  ASSERT_TRUE(bridge_->Resend());
  ASSERT_EQ(link_->NextSample(2.0, &s), SampleEvent::kDuplicate);
  EXPECT_EQ(s.seq, 0u);
  ASSERT_TRUE(link_->Publish(test::MakeEstimate(0)));
  std::this_thread::sleep_for(milliseconds(200));
  ContactEstimate polled[4];
  EXPECT_EQ(bridge_->PollEstimates(polled, 4), 0);
  EXPECT_EQ(bridge_->counters().estimates_duplicate, 1u);
  EXPECT_EQ(link_->counters().duplicates, 1u);
  EXPECT_EQ(link_->counters().seq_gaps, 0u);
}

// The estimator starts 0.5 s after the simulator: with the start handshake the realtime loop
// waits for it and its first sample is answered, so the estimator sees every seq from 0.
TEST_F(DegradationTest, StartHandshakeLosesNoSampleWhenTheEstimatorComesLate) {
  SimLoopOptions lo;
  lo.mode = ClockMode::kRealtime;
  lo.start_handshake = true;
  lo.connect_timeout_s = 10.0;
  SimLoop loop(options_, lo);
  std::unique_ptr<test::EchoEstimator> estimator;
  std::thread late([&] {
    std::this_thread::sleep_for(milliseconds(500));
    estimator = std::make_unique<test::EchoEstimator>(options_);
  });
  loop.Start();
  late.join();
  ContactEstimate out[64];
  int answered = 0;
  const int kTicks = 300;
  for (int k = 0; k < kTicks; ++k) {
    answered += loop.Tick(test::MakeSample(k), test::MakeTruth(k), out, 64);
  }
  answered += loop.Finish(1.0, out, 64);
  // Seq 0 reached the estimator, and every sample after it was handed on or, if the loaded
  // machine starved the stand-in, dropped as a stale backlog: none was lost to discovery.
  EXPECT_EQ(estimator->first_seq(), 0u);
  const EstimatorLinkCounters c = estimator->counters();
  EXPECT_EQ(c.samples_accepted + c.samples_dropped, static_cast<uint64_t>(kTicks));
  EXPECT_EQ(c.samples_missing, c.samples_dropped);
  EXPECT_GE(answered, 1);
}

}  // namespace
}  // namespace legwheel::transport
