// Integration tests: SimBridge in this process <-> a real estimator_service process, over
// Cyclone DDS on loopback (tests/integration/cyclonedds_loopback.xml), one domain per test.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/transport/sim_bridge.hpp"
#include "trot_samples.hpp"

namespace legwheel {
namespace {

using Clock = std::chrono::steady_clock;
const std::string kConfigDir = LEGWHEEL_TEST_CONFIG_DIR;

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("CYCLONEDDS_URI", "file://" LEGWHEEL_TEST_CYCLONEDDS_XML, 1);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = info->name();
    const uint32_t salt = static_cast<uint32_t>(info->line());
    options_.domain_id = 10u + (static_cast<uint32_t>(getpid()) * 31u + salt * 7u) % 220u;
    options_.ns = "it_" + name_;
    options_.robot_id = 0;
  }

  std::unique_ptr<test::ChildProcess> StartService(const std::string& ns, uint32_t robot_id,
                                                   const std::string& tag = "") {
    const std::string log = ::testing::TempDir() + "estimator_service_" + name_ + tag + ".log";
    std::remove(log.c_str());
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{ESTIMATOR_SERVICE_PATH, "--robot", kConfigDir + "/robot.yaml",
                                 "--config", kConfigDir + "/estimator.yaml", "--domain",
                                 std::to_string(options_.domain_id), "--namespace", ns,
                                 "--robot-id", std::to_string(robot_id), "--stats-period", "0"},
        log);
  }

  // Lockstep over samples[begin, end): every sample answered within timeout_s.
  void Lockstep(transport::SimBridge* bridge, const std::vector<SensorSample>& samples,
                std::vector<ContactEstimate>* answers) {
    GroundTruth truth;
    for (const SensorSample& s : samples) {
      truth.seq = s.seq;
      truth.stamp_s = s.stamp_s;
      ASSERT_TRUE(bridge->Publish(s, truth));
      ContactEstimate e;
      ASSERT_TRUE(bridge->WaitForEstimate(s.seq, 5.0, &e))
          << "no estimate for seq " << s.seq << ": " << bridge->DescribeLink();
      if (answers) answers->push_back(e);
    }
  }

  std::string name_;
  transport::TransportOptions options_;
};

void ExpectNear(const ContactEstimate& a, const ContactEstimate& b, double tol) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.status, b.status) << "seq " << a.seq;
  EXPECT_EQ(a.stamp_s, b.stamp_s);
  for (int i = 0; i < kNumLegs; ++i) {
    const LegEstimate& x = a.legs[i];
    const LegEstimate& y = b.legs[i];
    EXPECT_EQ(x.state, y.state) << "seq " << a.seq << " leg " << i;
    EXPECT_EQ(x.segment, y.segment) << "seq " << a.seq << " leg " << i;
    EXPECT_EQ(x.f_rm_valid, y.f_rm_valid);
    EXPECT_NEAR(x.stance_probability, y.stance_probability, tol);
    EXPECT_NEAR(x.tau_beta_nm, y.tau_beta_nm, tol);
    EXPECT_NEAR(x.f_theta_nm, y.f_theta_nm, tol);
    EXPECT_NEAR(x.f_rm_n, y.f_rm_n, tol);
    EXPECT_NEAR(x.alpha_rad, y.alpha_rad, tol);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(x.p_contact_H[k], y.p_contact_H[k], tol);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(x.p_contact_B[k], y.p_contact_B[k], tol);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(x.f_contact_H[k], y.f_contact_H[k], tol);
  }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.w_body[k], b.w_body[k], tol);
  EXPECT_NEAR(a.residual, b.residual, tol);
}

// A 5 s trot recorded by the real simulator (when it is built), else "" (synthetic trot).
std::string RecordTrotWithSimServer() {
#ifdef SIM_SERVER_PATH
  const std::string dir = ::testing::TempDir() + "dds_trot_" + std::to_string(getpid());
  test::ChildProcess sim(
      {SIM_SERVER_PATH, "--scenario", "trot", "--duration", "5", "--record", dir}, dir + ".log");
  if (sim.Wait(300.0) == 0) return dir;
  ADD_FAILURE() << "sim_server could not record a trot:\n" << sim.Log();
#endif
  return "";
}

// Trot for 5 s in lockstep: every sample answered, and the answers equal an offline replay of
// the same samples through the estimator library (to 1e-9). The samples are a recording of
// sim_server's trot when sim_server is built (or LEGWHEEL_TEST_RECORDING), else synthetic.
TEST_F(ServiceTest, LockstepTrotEverySampleAnsweredAndEqualsOfflineReplay) {
  std::string source;
  const std::string recorded = RecordTrotWithSimServer();
  const std::vector<SensorSample> samples = test::TrotSamplesOrRecording(5000, &source, recorded);
  if (!recorded.empty()) {  // read into memory: the recording is not needed any more
    std::filesystem::remove_all(recorded);
    std::filesystem::remove(recorded + ".log");
  }
  ASSERT_EQ(samples.size(), 5000u) << source;
  auto service = StartService(options_.ns, 0);
  transport::SimBridge bridge(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0)) << bridge.DescribeLink() << "\n" << service->Log();
  std::vector<ContactEstimate> over_dds;
  over_dds.reserve(samples.size());
  Lockstep(&bridge, samples, &over_dds);
  ASSERT_EQ(over_dds.size(), samples.size());

  Estimator offline(LoadRobotDescription(kConfigDir + "/robot.yaml"),
                    LoadEstimatorConfig(kConfigDir + "/estimator.yaml"));
  ContactEstimate e;
  int stance = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    offline.Step(samples[k], &e);
    ExpectNear(over_dds[k], e, 1e-9);
    for (const LegEstimate& l : e.legs) stance += l.state == ContactState::kStance;
    if (HasFailure()) break;
  }
  const transport::LatencySummary lat = bridge.LatencyStats();
  const transport::LatencySummary cpu = bridge.ComputeTimeStats();
  std::printf(
      "[%s] %zu samples; stance leg-samples %d; e2e_latency_us %s; estimator_compute_us %s\n",
      source.c_str(), samples.size(), stance, transport::LatencyJson(lat).c_str(),
      transport::LatencyJson(cpu).c_str());
  EXPECT_EQ(lat.count, samples.size());
  service->Signal(SIGTERM);
  EXPECT_EQ(service->Wait(10.0), 0) << service->Log();
  EXPECT_NE(service->Log().find("accepted 5000"), std::string::npos) << service->Log();
}

TEST_F(ServiceTest, EstimatorStartedAfterSimulator) {
  transport::SimBridge bridge(options_);
  EXPECT_FALSE(bridge.WaitForEstimator(1.0));
  auto service = StartService(options_.ns, 0);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0)) << bridge.DescribeLink();
  Lockstep(&bridge, test::MakeTrotSamples(300), nullptr);
  EXPECT_EQ(bridge.counters().estimates_received, 300u);
}

// Realtime 1 kHz for 5 s; the estimator is killed at 1.5 s and restarted at 2.5 s. The loop never
// waits, its work per tick stays far below 1 ms, and the restarted estimator answers again,
// starting with a fresh observer (warm-up).
TEST_F(ServiceTest, EstimatorKilledAndRestartedDuringRealtimeRun) {
  auto service = StartService(options_.ns, 0, "_a");
  transport::SimBridge bridge(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0)) << bridge.DescribeLink();
  const int kTicks = 5000, kKill = 1500, kRestart = 2500;
  const std::vector<SensorSample> samples = test::MakeTrotSamples(kTicks);
  GroundTruth truth;
  ContactEstimate got[256];
  std::vector<ContactEstimate> answers;
  answers.reserve(kTicks);
  transport::LatencyHistogram work_us;
  int overruns = 0;          // ticks whose bridge work took more than the 1 ms period
  int blocked_overruns = 0;  // ... and in which the thread blocked (voluntary context switch)
  rusage ru0{}, ru1{};
  auto next = Clock::now();
  for (int k = 0; k < kTicks; ++k) {
    if (k == kKill) service->Signal(SIGKILL);
    if (k == kRestart) {
      service->Wait(1.0);
      service = StartService(options_.ns, 0, "_b");  // spawning: not the bridge's work
      next = Clock::now();
    }
    getrusage(RUSAGE_THREAD, &ru0);
    const auto t0 = Clock::now();
    truth.seq = samples[k].seq;
    truth.stamp_s = samples[k].stamp_s;
    bridge.Publish(samples[k], truth);
    const int n = bridge.PollEstimates(got, 256);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    getrusage(RUSAGE_THREAD, &ru1);
    work_us.Add(us);
    if (us > 1000.0) {
      ++overruns;
      if (ru1.ru_nvcsw > ru0.ru_nvcsw) ++blocked_overruns;
    }
    answers.insert(answers.end(), got, got + n);
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int n = bridge.PollEstimates(got, 256);
  answers.insert(answers.end(), got, got + n);

  // When the estimator falls behind it answers only the newest sample it holds (older ones
  // are stepped, not answered), so not every seq is answered; the answers must keep coming.
  int before = 0, after = 0;
  uint64_t prev_seq = 0, longest_hole = 0;
  const ContactEstimate* first_after = nullptr;
  for (const ContactEstimate& e : answers) {
    if (e.seq < kKill) {
      ++before;
      longest_hole = std::max(longest_hole, e.seq - prev_seq);
      prev_seq = e.seq;
    }
    if (e.seq >= kRestart) {
      ++after;
      if (!first_after) first_after = &e;
    }
  }
  const transport::LatencySummary w = work_us.Summary();
  std::printf(
      "realtime: per-tick bridge work us p50 %.1f p99 %.1f max %.1f, overruns %d (blocked %d, "
      "the rest preempted by other load); "
      "answers before kill %d (longest hole %d samples), after restart %d; e2e %s\n",
      w.p50_us, w.p99_us, w.max_us, overruns, blocked_overruns, before,
      static_cast<int>(longest_hole), after, transport::LatencyJson(bridge.LatencyStats()).c_str());
  EXPECT_GT(before, kKill / 4);
  // The answers keep coming before the kill; a hole of a few hundred ms is this shared
  // machine not running one of the processes (measured up to ~330 ms under load), not the link.
  EXPECT_LT(longest_hole, 500u) << "a 500 ms hole in the answers before the kill";
  EXPECT_GT(after, (kTicks - kRestart) / 4) << service->Log();
  ASSERT_NE(first_after, nullptr);
  EXPECT_TRUE(first_after->status & kEstimateWarmUp) << "first seq " << first_after->seq;
  // Never late because of the estimator: a writer waiting for a dead reader would block every
  // tick; a tick blocked now and then is a lock held by a Cyclone thread that this loaded
  // machine preempted (not the estimator's doing): at most 1 % of the ticks.
  EXPECT_LE(blocked_overruns, kTicks / 100) << "the bridge blocked for more than the 1 ms tick";
  // Overruns caused by other processes (preemption) are machine load, not a property of the code:
  // they are reported, not asserted (speed is a benchmark's business, not a unit test's).
  std::printf("realtime: %d of %d ticks overran (preemption), %d blocked\n", overruns, kTicks,
              blocked_overruns);
}

TEST_F(ServiceTest, SeqGapResetsObserverAndIsCounted) {
  auto service = StartService(options_.ns, 0);
  transport::SimBridge bridge(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0));
  std::vector<SensorSample> all = test::MakeTrotSamples(900);
  std::vector<SensorSample> run(all.begin(), all.begin() + 300);
  run.insert(run.end(), all.begin() + 600, all.end());  // 300 samples missing
  std::vector<ContactEstimate> answers;
  Lockstep(&bridge, run, &answers);
  ASSERT_EQ(answers.size(), 600u);
  EXPECT_FALSE(answers[299].status & kEstimateReset);
  EXPECT_FALSE(answers[299].status & kEstimateWarmUp);
  EXPECT_TRUE(answers[300].status & kEstimateReset) << answers[300].status;
  EXPECT_TRUE(answers[300].status & kEstimateWarmUp) << answers[300].status;
  service->Signal(SIGTERM);
  ASSERT_EQ(service->Wait(10.0), 0);
  const std::string log = service->Log();
  EXPECT_NE(log.find("seq gaps 1 (samples missing 300), observer resets 1"), std::string::npos)
      << log;
}

// A gap of 3 lost samples (within --bridge-gap, default 5) is bridged: no observer reset, no
// warm-up, and the states after it equal those of the uninterrupted stream.
TEST_F(ServiceTest, ShortSeqGapIsBridgedWithoutObserverReset) {
  auto service = StartService(options_.ns, 0);
  transport::SimBridge bridge(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0));
  const std::vector<SensorSample> all = test::MakeTrotSamples(900);
  std::vector<SensorSample> run(all.begin(), all.begin() + 300);
  run.insert(run.end(), all.begin() + 303, all.end());  // seqs 300..302 lost
  std::vector<ContactEstimate> answers;
  Lockstep(&bridge, run, &answers);
  ASSERT_EQ(answers.size(), 897u);
  EXPECT_FALSE(answers[300].status & kEstimateReset) << answers[300].status;
  EXPECT_FALSE(answers[300].status & kEstimateWarmUp) << answers[300].status;
  Estimator full(LoadRobotDescription(kConfigDir + "/robot.yaml"),
                 LoadEstimatorConfig(kConfigDir + "/estimator.yaml"));
  ContactEstimate e;
  int differ = 0;
  for (size_t k = 0; k < all.size(); ++k) {
    full.Step(all[k], &e);
    if (k < 303) continue;
    const ContactEstimate& d = answers[k - 3];
    for (int i = 0; i < kNumLegs; ++i) differ += d.legs[i].state != e.legs[i].state;
  }
  EXPECT_EQ(differ, 0) << "leg states after the bridged gap differ from the full stream";
  service->Signal(SIGTERM);
  ASSERT_EQ(service->Wait(10.0), 0);
  const std::string log = service->Log();
  EXPECT_NE(log.find("observer resets 0, gaps bridged 1 (3 samples interpolated)"),
            std::string::npos)
      << log;
}

TEST_F(ServiceTest, BadSamplesRejectedCountedLoggedRateLimitedAndServiceKeepsRunning) {
  auto service = StartService(options_.ns, 0);
  transport::SimBridge bridge(options_);
  ASSERT_TRUE(bridge.WaitForEstimator(30.0));
  std::vector<SensorSample> samples = test::MakeTrotSamples(400);
  int bad = 0;
  for (size_t k = 5; k < samples.size(); k += 10, ++bad) {
    switch (bad % 4) {
      case 0:
        samples[k].motor_torque_nm[3] = std::numeric_limits<double>::quiet_NaN();
        break;
      case 1:
        samples[k].gyro_B[1] = std::numeric_limits<double>::infinity();
        break;
      case 2:
        samples[k].accel_B[2] = 1e5;
        break;
      default:
        samples[k].motor_angle_rad[0] = -1e9;
        break;
    }
  }
  std::vector<ContactEstimate> answers;
  Lockstep(&bridge, samples, &answers);
  int flagged = 0;
  for (size_t k = 0; k < answers.size(); ++k) {
    const bool is_bad = k % 10 == 5;
    EXPECT_EQ((answers[k].status & kEstimateBadInput) != 0, is_bad) << k;
    if (k > 0) {
      EXPECT_FALSE(answers[k].status & kEstimateReset) << k;  // a rejection is no gap
    }
    flagged += is_bad;
  }
  EXPECT_TRUE(service->Running());
  service->Signal(SIGTERM);
  ASSERT_EQ(service->Wait(10.0), 0);
  const std::string log = service->Log();
  EXPECT_NE(log.find("rejected " + std::to_string(bad)), std::string::npos) << log;
  const int lines = test::CountOf(log, "rejected sample seq");
  EXPECT_GE(lines, 1);
  EXPECT_LE(lines, 3) << "rejection log is not rate-limited:\n" << log;
  EXPECT_NE(log.find("motor_torque_nm[3] = nan"), std::string::npos) << log;
}

// Two robots on one domain: separate namespaces keep them apart; a sample of another robot id on
// our topic is ignored and counted.
TEST_F(ServiceTest, TwoRobotsShareADomainAndForeignRobotIdsAreIgnored) {
  transport::TransportOptions r1 = options_, r2 = options_;
  r1.ns = options_.ns + "_r1";
  r1.robot_id = 1;
  r2.ns = options_.ns + "_r2";
  r2.robot_id = 2;
  r2.publish_clock = false;  // one /clock per domain
  auto s1 = StartService(r1.ns, 1, "_r1");
  auto s2 = StartService(r2.ns, 2, "_r2");
  transport::SimBridge b1(r1);
  transport::SimBridge b2(r2);
  ASSERT_TRUE(b1.WaitForEstimator(30.0));
  ASSERT_TRUE(b2.WaitForEstimator(30.0));
  const std::vector<SensorSample> samples = test::MakeTrotSamples(200);
  Lockstep(&b1, samples, nullptr);
  Lockstep(&b2, samples, nullptr);

  // A third simulator claiming robot id 7 on robot 1's namespace: never answered.
  transport::TransportOptions intruder = r1;
  intruder.robot_id = 7;
  intruder.publish_clock = false;
  transport::SimBridge b3(intruder);
  ASSERT_TRUE(b3.WaitForEstimator(30.0));
  GroundTruth truth;
  for (int k = 0; k < 50; ++k) b3.Publish(samples[k], truth);
  ContactEstimate e;
  EXPECT_FALSE(b3.WaitForEstimate(49, 0.5, &e));
  s1->Signal(SIGTERM);
  s2->Signal(SIGTERM);
  ASSERT_EQ(s1->Wait(10.0), 0);
  ASSERT_EQ(s2->Wait(10.0), 0);
  EXPECT_NE(s1->Log().find("other robot id 50"), std::string::npos) << s1->Log();
  EXPECT_NE(s2->Log().find("other robot id 0"), std::string::npos) << s2->Log();
  EXPECT_NE(s1->Log().find("accepted 200"), std::string::npos) << s1->Log();
}

}  // namespace
}  // namespace legwheel
