// detector_tune's command line is range-checked like every other program's: each test starts
// it with one bad value and checks that it stops with a non-zero status before loading
// anything, with a message naming the flag. A positive control shows the limits are accepted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "child_process.hpp"

namespace legwheel {
namespace {

// A small recording (sensors.csv, truth.csv): the fuzzer's seed excerpt.
const std::string kRecording = std::string(LEGWHEEL_FUZZ_DIR) + "/corpus/recording";

struct Result {
  int status = 0;
  std::string log;
};

Result Tune(std::vector<std::string> extra) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string log = ::testing::TempDir() + "detector_tune_" + info->name() + "_" +
                          std::to_string(getpid()) + ".log";
  std::remove(log.c_str());
  std::vector<std::string> args = {DETECTOR_TUNE_PATH};
  args.insert(args.end(), extra.begin(), extra.end());
  test::ChildProcess p(args, log);
  Result r;
  r.status = p.Wait(120.0);
  r.log = p.Log();
  return r;
}

// The run stopped with an error naming `flag`, before it loaded a recording.
void ExpectRefused(const Result& r, const std::string& flag) {
  EXPECT_GT(r.status, 0) << "did not refuse (or crashed): " << r.log;
  EXPECT_NE(r.log.find(flag), std::string::npos) << "message does not name " << flag << ":\n"
                                                 << r.log;
  EXPECT_EQ(r.log.find("start "), std::string::npos) << "the search started: " << r.log;
}

TEST(DetectorTuneCli, SearchNegativeRefused) {
  ExpectRefused(Tune({"--search", "-1", kRecording}), "--search");
}
TEST(DetectorTuneCli, SearchAboveMaximumRefused) {
  ExpectRefused(Tune({"--search", "1000001", kRecording}), "--search");
}
TEST(DetectorTuneCli, SearchNotAnIntegerRefused) {
  ExpectRefused(Tune({"--search", "nan", kRecording}), "--search");
}
TEST(DetectorTuneCli, SeedNegativeRefused) {
  ExpectRefused(Tune({"--search", "1", "--seed", "-7", kRecording}), "--seed");
}
TEST(DetectorTuneCli, SeedAboveMaximumRefused) {
  ExpectRefused(Tune({"--search", "1", "--seed", "99999999999", kRecording}), "--seed");
}
TEST(DetectorTuneCli, MissingRobotFileRefused) {
  ExpectRefused(Tune({"--robot", "/nonexistent/robot.yaml", kRecording}), "--robot");
}
TEST(DetectorTuneCli, MissingStartFileRefused) {
  ExpectRefused(Tune({"--search", "1", "--start", "/nonexistent/e.yaml", kRecording}), "--start");
}
TEST(DetectorTuneCli, PeriodNanRefused) {
  ExpectRefused(Tune({"--search", "1", kRecording + ":nan"}), "recordings");
}
TEST(DetectorTuneCli, PeriodInfRefused) {
  ExpectRefused(Tune({"--search", "1", kRecording + ":inf"}), "recordings");
}
TEST(DetectorTuneCli, PeriodNegativeRefused) {
  ExpectRefused(Tune({"--search", "1", kRecording + ":-1"}), "recordings");
}
TEST(DetectorTuneCli, MissingRecordingFolderRefused) {
  ExpectRefused(Tune({"--search", "1", "/nonexistent/walk:0.8"}), "recordings");
}
TEST(DetectorTuneCli, NoRecordingRefused) { ExpectRefused(Tune({"--search", "1"}), "recordings"); }
TEST(DetectorTuneCli, FlagWithoutValueRefused) {
  ExpectRefused(Tune({kRecording, "--search"}), "--search");
}

// Positive control: the limits themselves are accepted and the search runs.
TEST(DetectorTuneCli, LimitsAccepted) {
  const Result r = Tune({"--search", "1", "--seed", "2147483647", kRecording + ":1e6"});
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("start "), std::string::npos) << r.log;
}

}  // namespace
}  // namespace legwheel
