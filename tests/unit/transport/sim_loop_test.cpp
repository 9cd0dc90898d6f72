// SimLoop clock modes over real Cyclone DDS (loopback) with an in-process stand-in estimator.
#include "legwheel/transport/sim_loop.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "dds_test_env.hpp"
#include "echo_estimator.hpp"

namespace legwheel::transport {
namespace {

// Voluntary context switches of the calling thread so far (sleeps and blocking waits).
long VoluntarySwitches() {
  rusage ru{};
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nvcsw;
}

using Clock = std::chrono::steady_clock;

class SimLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::UseLoopbackDds();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    transport_.domain_id = test::UniqueDomainId(300 + static_cast<uint32_t>(info->line()) % 97);
    transport_.ns = std::string("unit_loop_") + info->name();
  }
  TransportOptions transport_;
};

TEST(ClockMode, ParsesTheThreeNamesAndRejectsOthers) {
  EXPECT_EQ(ParseClockMode("lockstep"), ClockMode::kLockstep);
  EXPECT_EQ(ParseClockMode("realtime"), ClockMode::kRealtime);
  EXPECT_EQ(ParseClockMode("fast"), ClockMode::kFast);
  EXPECT_STREQ(ClockModeName(ClockMode::kRealtime), "realtime");
  try {
    ParseClockMode("Lockstep");
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("'Lockstep'"), std::string::npos);
  }
}

TEST_F(SimLoopTest, LockstepReturnsTheEstimateOfEachSample) {
  test::EchoEstimator estimator(transport_);
  SimLoop loop(transport_, SimLoopOptions{ClockMode::kLockstep});
  loop.Start();
  ContactEstimate e[4];
  for (uint64_t k = 0; k < 200; ++k) {
    ASSERT_EQ(loop.Tick(test::MakeSample(k), test::MakeTruth(k), e, 4), 1);
    EXPECT_EQ(e[0].seq, k);
  }
  const std::string json = "{" + loop.SummaryJsonMembers() + "}";
  EXPECT_NE(json.find("\"clock_mode\": \"lockstep\""), std::string::npos) << json;
  // The first sample is the start handshake, timed apart (handshake_s).
  EXPECT_NE(json.find("\"e2e_latency_us\": {\"count\": 199"), std::string::npos) << json;
  EXPECT_NE(json.find("\"estimator_compute_us\": {\"count\": 199"), std::string::npos) << json;
}

TEST_F(SimLoopTest, LockstepWithoutEstimatorFailsClearly) {
  SimLoopOptions options{ClockMode::kLockstep};
  options.connect_timeout_s = 0.3;
  SimLoop loop(transport_, options);
  try {
    loop.Start();
    FAIL() << "expected TransportError";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("no estimator_service connected within 0.3 s"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(SimLoopTest, LockstepTimeoutNamesTheSample) {
  auto estimator = std::make_unique<test::EchoEstimator>(transport_);
  SimLoopOptions options{ClockMode::kLockstep};
  options.estimate_timeout_s = 0.3;
  SimLoop loop(transport_, options);
  loop.Start();
  ContactEstimate e;
  ASSERT_EQ(loop.Tick(test::MakeSample(0), test::MakeTruth(0), &e, 1), 1);
  estimator.reset();  // the estimator dies
  try {
    loop.Tick(test::MakeSample(1), test::MakeTruth(1), &e, 1);
    FAIL() << "expected TransportError";
  } catch (const TransportError& err) {
    EXPECT_NE(std::string(err.what()).find("no estimate for sample seq 1 within 0.3 s"),
              std::string::npos)
        << err.what();
  }
}

TEST_F(SimLoopTest, RealtimeKeepsTheWallClockAndNeverWaits) {
  test::EchoEstimator estimator(transport_);
  SimLoop loop(transport_, SimLoopOptions{ClockMode::kRealtime});
  loop.bridge().WaitForEstimator(5.0);  // only so that every sample is answered
  loop.Start();
  ContactEstimate e[64];
  int received = 0;
  const auto t0 = Clock::now();
  for (uint64_t k = 0; k < 500; ++k)
    received += loop.Tick(test::MakeSample(k), test::MakeTruth(k), e, 64);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  received += loop.Finish(0.5, e, 64);
  EXPECT_GE(elapsed_s, 0.49);
  // Every estimate that came is handed out (fewer than 500 when the machine starved the
  // stand-in estimator: it then answers only the newest sample it holds).
  EXPECT_GT(received, 0);
  EXPECT_EQ(static_cast<uint64_t>(received), loop.bridge().counters().estimates_received);
  const SimLoopStats s = loop.stats();
  EXPECT_EQ(s.ticks, 500u);
  EXPECT_LE(s.bridge_blocked_ticks, 5u);  // a preempted Cyclone lock holder now and then
}

TEST_F(SimLoopTest, RealtimeWithoutEstimatorPacesAndReturnsNoEstimates) {
  SimLoop loop(transport_, SimLoopOptions{ClockMode::kRealtime});
  loop.Start();
  ContactEstimate e[8];
  const auto t0 = Clock::now();
  for (uint64_t k = 0; k < 300; ++k)
    EXPECT_EQ(loop.Tick(test::MakeSample(k), test::MakeTruth(k), e, 8), 0);
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(elapsed_s, 0.29);
}

TEST_F(SimLoopTest, FastDoesNotSleep) {
  test::EchoEstimator estimator(transport_);
  SimLoop loop(transport_, SimLoopOptions{ClockMode::kFast});
  loop.bridge().WaitForEstimator(5.0);
  loop.Start();
  ContactEstimate e[64];
  int received = 0;
  // Not timed (a loaded machine can make 500 ticks take any time): a paced loop sleeps once
  // per tick, a voluntary context switch each; fast mode may only block now and then on the
  // lock it shares with the estimates' listener thread.
  const long switches0 = VoluntarySwitches();
  for (uint64_t k = 0; k < 500; ++k)
    received += loop.Tick(test::MakeSample(k), test::MakeTruth(k), e, 64);
  const long switches = VoluntarySwitches() - switches0;
  std::printf("fast: %ld voluntary context switches in 500 ticks\n", switches);
  EXPECT_LT(switches, 250);
  received += loop.Finish(0.5, e, 64);
  // The estimator's reader keeps 64 samples: a burst faster than it can answer may lose some.
  EXPECT_GT(received, 0);
}

}  // namespace
}  // namespace legwheel::transport
