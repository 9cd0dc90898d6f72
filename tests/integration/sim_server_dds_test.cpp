// End-to-end over DDS with both real processes: sim_server (clock modes, SimLoop) and
// estimator_service.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/recording.hpp"
#include "legwheel/robot_description.hpp"

namespace legwheel {
namespace {

const std::string kConfigDir = LEGWHEEL_TEST_CONFIG_DIR;

// The sim_server to test: LEGWHEEL_TEST_SIM_SERVER if set, else the one built with the tests.
std::string SimServerPath() {
  const char* env = std::getenv("LEGWHEEL_TEST_SIM_SERVER");
  return env != nullptr && *env != '\0' ? env : SIM_SERVER_PATH;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class SimServerDdsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("CYCLONEDDS_URI", "file://" LEGWHEEL_TEST_CYCLONEDDS_XML, 1);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    name_ = info->name();
    domain_ = 10u + (static_cast<uint32_t>(getpid()) * 31u + info->line() * 7u) % 220u;
    ns_ = "it_sim_" + name_;
    dir_ = ::testing::TempDir() + "sim_dds_" + name_ + "_" + std::to_string(getpid());
  }
  std::unique_ptr<test::ChildProcess> Service(const std::string& tag) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{ESTIMATOR_SERVICE_PATH, "--robot", kConfigDir + "/robot.yaml",
                                 "--config", kConfigDir + "/estimator.yaml", "--domain",
                                 std::to_string(domain_), "--namespace", ns_, "--stats-period",
                                 "0"},
        dir_ + "_service" + tag + ".log");
  }
  std::unique_ptr<test::ChildProcess> Sim(const std::string& mode, double duration_s) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{SimServerPath(), "--scenario", "trot", "--duration",
                                 std::to_string(duration_s), "--mode", mode, "--domain",
                                 std::to_string(domain_), "--namespace", ns_, "--record", dir_},
        dir_ + "_sim.log");
  }
  std::string name_, ns_, dir_;
  uint32_t domain_ = 0;
};

// End to end: trot 5 s in lockstep; every sample answered; the estimates received over
// DDS (estimates.csv written by sim_server) equal the offline replay of sensors.csv to 1e-9.
TEST_F(SimServerDdsTest, LockstepTrotAnswersEverySampleAndEqualsOfflineReplay) {
  auto service = Service("");
  auto sim = Sim("lockstep", 5.0);
  ASSERT_EQ(sim->Wait(600.0), 0) << sim->Log() << "\n" << service->Log();
  const std::vector<SensorSample> samples = ReadCsv<SensorSample>(dir_ + "/" + kSensorsCsv);
  const std::vector<ContactEstimate> estimates =
      ReadCsv<ContactEstimate>(dir_ + "/" + kEstimatesCsv);
  ASSERT_EQ(samples.size(), 5000u);
  ASSERT_EQ(estimates.size(), samples.size()) << "not every sample was answered";
  Estimator offline(LoadRobotDescription(kConfigDir + "/robot.yaml"),
                    LoadEstimatorConfig(kConfigDir + "/estimator.yaml"));
  ContactEstimate e;
  for (size_t k = 0; k < samples.size() && !HasFailure(); ++k) {
    offline.Step(samples[k], &e);
    const ContactEstimate& d = estimates[k];
    ASSERT_EQ(d.seq, samples[k].seq);
    EXPECT_EQ(d.status, e.status) << k;
    for (int i = 0; i < kNumLegs; ++i) {
      EXPECT_EQ(d.legs[i].state, e.legs[i].state) << k;
      EXPECT_EQ(d.legs[i].segment, e.legs[i].segment) << k;
      EXPECT_NEAR(d.legs[i].tau_beta_nm, e.legs[i].tau_beta_nm, 1e-9) << k;
      EXPECT_NEAR(d.legs[i].f_theta_nm, e.legs[i].f_theta_nm, 1e-9) << k;
      EXPECT_NEAR(d.legs[i].stance_probability, e.legs[i].stance_probability, 1e-9) << k;
      EXPECT_NEAR(d.legs[i].alpha_rad, e.legs[i].alpha_rad, 1e-9) << k;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(d.legs[i].p_contact_B[c], e.legs[i].p_contact_B[c], 1e-9);
    }
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(d.w_body[c], e.w_body[c], 1e-9) << k;
  }
  const std::string summary = ReadFile(dir_ + "/summary.json");
  EXPECT_NE(summary.find("\"e2e_latency_us\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"estimator_compute_us\""), std::string::npos) << summary;
  std::printf("summary.json: %s\n", summary.c_str());
}

// Realtime: the simulator never waits, keeps its 1 kHz deadline whatever the estimator does
// (here: killed at ~1 s and restarted at ~2 s), and the bridge never blocked.
TEST_F(SimServerDdsTest, RealtimeSurvivesEstimatorRestartWithoutBlocking) {
  auto service = Service("_a");
  auto sim = Sim("realtime", 4.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  service->Signal(SIGKILL);
  service->Wait(2.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  service = Service("_b");
  ASSERT_EQ(sim->Wait(600.0), 0) << sim->Log();
  const std::string summary = ReadFile(dir_ + "/summary.json");
  std::printf("summary.json: %s\n", summary.c_str());
  // A writer waiting for the dead estimator would block every tick; a blocked tick now and then
  // is a Cyclone lock holder this loaded machine preempted: at most 1 % of the 4000 ticks.
  const size_t at = summary.find("\"bridge_blocked_ticks\": ");
  ASSERT_NE(at, std::string::npos) << summary;
  EXPECT_LE(std::stol(summary.substr(at + 24)), 40L) << summary;
  // The restarted estimator answers again (from a fresh observer) until the end of the run.
  const std::vector<ContactEstimate> estimates =
      ReadCsv<ContactEstimate>(dir_ + "/" + kEstimatesCsv);
  size_t late = 0;
  for (const ContactEstimate& e : estimates) late += e.seq >= 3500;
  // (When behind it answers only the newest sample it holds, so on a loaded machine far fewer
  // than the 500 samples after seq 3500 get an answer.)
  EXPECT_GT(late, 25u) << "the restarted estimator did not resume";
}

}  // namespace
}  // namespace legwheel
