// Every command-line value is range-checked like the config files: each test starts one
// executable with one bad value and checks that it stops with a non-zero status before running,
// with a message naming the flag. Positive controls show the limits themselves are accepted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace legwheel {
namespace {

struct Result {
  int status = 0;
  std::string log;
};

Result RunProgram(std::vector<std::string> args) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string log =
      ::testing::TempDir() + "cli_" + info->name() + "_" + std::to_string(getpid()) + ".log";
  std::remove(log.c_str());
  test::ChildProcess p(args, log);
  Result r;
  r.status = p.Wait(120.0);
  r.log = p.Log();
  std::remove(log.c_str());  // kept in r.log, which every failure message prints
  return r;
}

// The run stopped with an error naming `flag` (and, if given, `detail`).
void ExpectRefused(const Result& r, const std::string& flag, const std::string& detail = "") {
  EXPECT_NE(r.status, 0) << r.log;
  EXPECT_GT(r.status, 0) << "crashed instead of refusing: " << r.log;
  EXPECT_NE(r.log.find(flag), std::string::npos) << "message does not name " << flag << ":\n"
                                                 << r.log;
  if (!detail.empty()) {
    EXPECT_NE(r.log.find(detail), std::string::npos) << r.log;
  }
  EXPECT_EQ(r.log.find(" s, dt "), std::string::npos) << "the run started: " << r.log;
}

Result Sim(std::vector<std::string> extra) {
  std::vector<std::string> args = {SIM_SERVER_PATH};
  args.insert(args.end(), extra.begin(), extra.end());
  return RunProgram(args);
}

// --- sim_server ---------------------------------------------------------------------------
TEST(SimServerCli, DurationNanRefused) { ExpectRefused(Sim({"--duration", "nan"}), "--duration"); }
TEST(SimServerCli, DurationInfRefused) { ExpectRefused(Sim({"--duration", "inf"}), "--duration"); }
TEST(SimServerCli, SpeedNanRefused) {
  ExpectRefused(Sim({"--scenario", "trot", "--speed", "nan"}), "--speed");
}
TEST(SimServerCli, SpeedAboveGaitRangeRefused) {
  ExpectRefused(Sim({"--scenario", "trot", "--speed", "100"}), "--speed");
}
TEST(SimServerCli, SpeedWithStandRefused) {
  ExpectRefused(Sim({"--scenario", "stand", "--speed", "0.2"}), "--speed", "stand");
}
TEST(SimServerCli, StandHeightWithWheelRefused) {
  ExpectRefused(Sim({"--scenario", "wheel", "--stand-height", "0.2"}), "--stand-height", "wheel");
}
TEST(SimServerCli, SwingHeightNanRefused) {
  ExpectRefused(Sim({"--scenario", "walk", "--swing-height", "nan"}), "--swing-height");
}
TEST(SimServerCli, SeedNegativeRefused) { ExpectRefused(Sim({"--seed", "-7"}), "--seed"); }
TEST(SimServerCli, SeedAboveSimYamlMaximumRefused) {
  ExpectRefused(Sim({"--seed", "99999999999"}), "--seed", "2147483647");
}
TEST(SimServerCli, StairHeightAboveSimYamlRangeRefused) {
  ExpectRefused(Sim({"--scenario", "climb_toe", "--stair-height", "10"}), "--stair-height");
}
TEST(SimServerCli, StairHeightNegativeRefused) {
  ExpectRefused(Sim({"--scenario", "climb_toe", "--stair-height", "-1"}), "--stair-height");
}
TEST(SimServerCli, StairDepthZeroRefused) {
  ExpectRefused(Sim({"--scenario", "climb_toe", "--stair-depth", "0"}), "--stair-depth");
}
TEST(SimServerCli, StairStartXNanRefused) {
  ExpectRefused(Sim({"--scenario", "climb_toe", "--stair-start-x", "nan"}), "--stair-start-x");
}
TEST(SimServerCli, StairHeightWithoutStairRefused) {
  ExpectRefused(Sim({"--scenario", "walk", "--stair-height", "0.1"}), "--stair-height", "no stair");
}
TEST(SimServerCli, ProgressNanRefused) { ExpectRefused(Sim({"--progress", "nan"}), "--progress"); }
TEST(SimServerCli, UnknownScenarioRefused) {
  ExpectRefused(Sim({"--scenario", "dance"}), "--scenario");
}
#ifdef LEGWHEEL_TEST_WITH_DDS
TEST(SimServerCli, EstimateTimeoutNegativeRefused) {
  ExpectRefused(Sim({"--mode", "lockstep", "--estimate-timeout", "-1"}), "--estimate-timeout");
}
TEST(SimServerCli, EstimateTimeoutNanRefused) {
  ExpectRefused(Sim({"--mode", "lockstep", "--estimate-timeout", "nan"}), "--estimate-timeout");
}
TEST(SimServerCli, ConnectTimeoutHugeRefused) {
  ExpectRefused(Sim({"--mode", "lockstep", "--connect-timeout", "1e300"}), "--connect-timeout");
}
TEST(SimServerCli, ConnectTimeoutZeroRefused) {
  ExpectRefused(Sim({"--mode", "lockstep", "--connect-timeout", "0"}), "--connect-timeout");
}
#endif
TEST(SimServerCli, SeedAtSimYamlMaximumAccepted) {
  const Result r = Sim({"--scenario", "stand", "--duration", "0.01", "--seed", "2147483647"});
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("seed 2147483647"), std::string::npos) << r.log;
}
TEST(SimServerCli, SeedZeroIsUsedNotTheDefault) {
  const Result r = Sim({"--scenario", "stand", "--duration", "0.01", "--seed", "0"});
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("seed 0"), std::string::npos) << r.log;
}

// Condition flags: each sets a sim.yaml key; the key's range applies and the error names both.
TEST(SimServerCli, FrictionZeroRefused) {
  ExpectRefused(Sim({"--friction", "0"}), "--friction", "[0.05, 3]");
}
TEST(SimServerCli, SlopeSixtyDegreesRefused) {
  ExpectRefused(Sim({"--slope", "60"}), "--slope", "[-20, 20]");
}
TEST(SimServerCli, PayloadHeavierThanTheRobotRefused) {
  ExpectRefused(Sim({"--payload-mass", "40"}), "--payload-mass", "heavier than the robot");
}
TEST(SimServerCli, PayloadComOutsideRangeRefused) {
  ExpectRefused(Sim({"--payload-com", "0", "0", "3"}), "--payload-com", "[-0.5, 0.5]");
}
TEST(SimServerCli, NegativeJointFrictionRefused) {
  ExpectRefused(Sim({"--joint-coulomb", "-1"}), "--joint-coulomb");
}
TEST(SimServerCli, RoughRmsNanRefused) {
  ExpectRefused(Sim({"--rough-rms", "nan"}), "--rough-rms");
}
TEST(SimServerCli, SlopeWithClimbRefused) {
  ExpectRefused(Sim({"--scenario", "climb_toe", "--slope", "5"}), "--slope", "flat");
}
TEST(SimServerCli, ConditionFlagsReachSummaryJson) {
  const std::string dir = ::testing::TempDir() + "cli_conditions_" + std::to_string(getpid());
  const Result r = Sim({"--scenario",
                        "stand",
                        "--duration",
                        "0.05",
                        "--slope",
                        "5",
                        "--payload-mass",
                        "2",
                        "--payload-com",
                        "0.1",
                        "0",
                        "0",
                        "--friction",
                        "1.1",
                        "--joint-viscous",
                        "0.02",
                        "--rate-variation",
                        "0.05",
                        "--record",
                        dir});
  ASSERT_EQ(r.status, 0) << r.log;
  std::ifstream f(dir + "/summary.json");
  const std::string json((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const char* member :
       {"\"slope_deg\": 5", "\"mass_kg\": 2", "\"com_offset_m\": [0.1, 0, 0]", "\"friction\": 1.1",
        "\"viscous_nms\": 0.02", "\"rate_amplitude\": 0.05"}) {
    EXPECT_NE(json.find(member), std::string::npos) << member << " not in\n" << json;
  }
  std::filesystem::remove_all(dir);
}

// --- estimator_service ---------------------------------------------------------------------
#ifdef ESTIMATOR_SERVICE_PATH
TEST(EstimatorServiceCli, StatsPeriodHugeRefused) {
  ExpectRefused(RunProgram({ESTIMATOR_SERVICE_PATH, "--stats-period", "1e300"}), "--stats-period");
}
TEST(EstimatorServiceCli, StatsPeriodNanRefused) {
  ExpectRefused(RunProgram({ESTIMATOR_SERVICE_PATH, "--stats-period", "nan"}), "--stats-period");
}
#endif

// --- estimator_replay ----------------------------------------------------------------------
TEST(EstimatorReplayCli, SettleNanRefused) {
  ExpectRefused(RunProgram({ESTIMATOR_REPLAY_PATH, "/tmp", "--settle", "nan"}), "--settle");
}
TEST(EstimatorReplayCli, PeriodInfRefused) {
  ExpectRefused(RunProgram({ESTIMATOR_REPLAY_PATH, "/tmp", "--period", "inf"}), "--period");
}
TEST(EstimatorReplayCli, UnwritableJsonFailsBeforeTheRun) {
  const std::string dir = ::testing::TempDir() + "cli_json_" + std::to_string(getpid());
  const Result rec = Sim({"--scenario", "stand", "--duration", "0.05", "--record", dir});
  ASSERT_EQ(rec.status, 0) << rec.log;
  const Result r = RunProgram({ESTIMATOR_REPLAY_PATH, dir, "--json", "/nonexistent/x.json"});
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("--json /nonexistent/x.json"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("samples from"), std::string::npos) << "ran before failing: " << r.log;
  EXPECT_EQ(r.log.find("metrics written"), std::string::npos) << r.log;
  std::filesystem::remove_all(dir);
}

// --- model_info ----------------------------------------------------------------------------
TEST(ModelInfoCli, ThetaNanRefused) {
  ExpectRefused(RunProgram({MODEL_INFO_PATH, "--theta", "nan"}), "--theta");
}
TEST(ModelInfoCli, BetaInfRefused) {
  ExpectRefused(RunProgram({MODEL_INFO_PATH, "--beta", "inf"}), "--beta");
}

}  // namespace
}  // namespace legwheel
