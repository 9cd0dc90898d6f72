// Where a lockstep sample's time goes, over real Cyclone DDS on loopback: resent copies of a
// sample still waiting are merged into one answer, the answer carries the write time of the
// copy it answers, a stalled estimator is a slow round trip and not loss recovery, and the
// resends back off while the estimator is silent.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds_test_env.hpp"
#include "echo_estimator.hpp"
#include "legwheel/transport/estimator_link.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "legwheel/transport/sim_loop.hpp"
#include "test_samples.hpp"

namespace legwheel::transport {
namespace {

using std::chrono::milliseconds;

class LockstepTimingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::UseLoopbackDds();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    options_.domain_id = test::UniqueDomainId(500 + static_cast<uint32_t>(info->line()) % 97);
    options_.ns = std::string("unit_timing_") + info->name();
  }
  // Runs a lockstep loop of `ticks` samples against `estimator`; returns the timing of
  // `watch_seq`.
  LockstepTiming RunLockstep(uint64_t ticks, uint64_t watch_seq, SimLoopStats* stats) {
    SimLoop loop(options_, SimLoopOptions{ClockMode::kLockstep});
    loop.Start();
    ContactEstimate e[4];
    LockstepTiming watched;
    for (uint64_t k = 0; k < ticks; ++k) {
      EXPECT_EQ(loop.Tick(test::MakeSample(k), test::MakeTruth(k), e, 4), 1);
      if (k == watch_seq) watched = loop.last_lockstep_timing();
    }
    *stats = loop.stats();
    return watched;
  }
  TransportOptions options_;
};

TEST_F(LockstepTimingTest, ResentCopiesOfAQueuedSampleAreMergedIntoOneAnswer) {
  SimBridge bridge(options_);
  EstimatorLink link(options_, SampleLimits{});
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  ASSERT_TRUE(bridge.PublishSample(test::MakeSample(0)));
  ASSERT_TRUE(bridge.Resend());
  ASSERT_TRUE(bridge.Resend());
  std::this_thread::sleep_for(milliseconds(200));  // all three copies queue up
  SensorSample s;
  ASSERT_EQ(link.NextSample(2.0, &s), SampleEvent::kSample);
  EXPECT_EQ(s.seq, 0u);
  EXPECT_EQ(link.NextSample(0.1, &s), SampleEvent::kTimeout);  // no duplicate to answer
  EXPECT_EQ(link.counters().copies_merged, 2u);
  EXPECT_EQ(link.counters().duplicates, 0u);
}

TEST_F(LockstepTimingTest, AnswerCarriesTheWriteTimeOfTheCopyItAnswers) {
  SimBridge bridge(options_);
  ASSERT_TRUE(bridge.PublishSample(test::MakeSample(0)));  // no reader yet: this copy is lost
  EstimatorLink link(options_, SampleLimits{});
  ASSERT_TRUE(bridge.WaitForEstimator(5.0));
  ASSERT_TRUE(bridge.Resend());
  const int64_t resent_ns = bridge.last_write_ns();
  SensorSample s;
  ASSERT_EQ(link.NextSample(2.0, &s), SampleEvent::kSample);
  ASSERT_TRUE(link.Publish(test::MakeEstimate(s.seq)));
  ContactEstimate e;
  AnswerTiming timing;
  ASSERT_TRUE(bridge.WaitForEstimate(0, 2.0, &e, &timing));
  EXPECT_EQ(timing.answered_write_ns, resent_ns);
  EXPECT_GT(timing.answered_write_ns, timing.first_write_ns);  // the first copy was lost
  EXPECT_GE(timing.arrival_ns, timing.answered_write_ns);
}

TEST_F(LockstepTimingTest, StalledEstimatorIsASlowRoundTripNotLossRecovery) {
  test::EchoEstimator estimator(options_, 50, milliseconds(80));
  SimLoopStats stats;
  const LockstepTiming t = RunLockstep(100, 50, &stats);
  EXPECT_EQ(t.seq, 50u);
  EXPECT_GE(t.resends, 1u);                // the simulator resent while the estimator slept
  EXPECT_EQ(t.loss_recovery_us, 0.0);      // but its first copy was answered
  EXPECT_GE(t.round_trip_us, 0.9 * 80e3);  // the stall is in the round trip
  EXPECT_EQ(stats.slow_by_loss_recovery, 0u);
  EXPECT_GE(stats.slow_samples, 1u);
  EXPECT_GE(estimator.counters().copies_merged, 1u);
}

TEST_F(LockstepTimingTest, ResendsBackOffWhileTheEstimatorIsSilent) {
  // 80 ms of silence: resending every 0.5 ms would be 160 copies; backing off by 1.5 up to
  // 2 x round trip + 4 ms, about 20.
  test::EchoEstimator estimator(options_, 50, milliseconds(80));
  SimLoopStats stats;
  const LockstepTiming t = RunLockstep(100, 50, &stats);
  EXPECT_GE(t.resends, 1u);
  EXPECT_LE(t.resends, 30u);
}

}  // namespace
}  // namespace legwheel::transport
