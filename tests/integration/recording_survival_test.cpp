// Recordings that survive: sim_server stopped by SIGINT / SIGTERM finishes its rows and writes
// summary.json saying it was interrupted; one killed by SIGKILL (or cut by a full disk) replays
// up to its last complete row with a warning naming the file and line; damaged recordings
// (duplicated, reversed, NaN truth) are refused by estimator_replay naming the file and line.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"

namespace legwheel {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

long FileSize(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : 0;
}

class RecordingSurvival : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = ::testing::TempDir() + "rec_" + info->name() + "_" + std::to_string(getpid());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Starts a long trot recording, waits until sensors.csv holds at least `bytes` bytes, sends
  // `sig`; returns the exit status.
  int RecordAndSignal(int sig, long bytes) {
    test::ChildProcess sim(
        {SIM_SERVER_PATH, "--scenario", "trot", "--duration", "600", "--record", dir_},
        dir_ + "_sim.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (FileSize(dir_ + "/sensors.csv") < bytes && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_GE(FileSize(dir_ + "/sensors.csv"), bytes) << "recording did not grow";
    sim.Signal(sig);
    const int status = sim.Wait(60.0);
    sim_log_ = sim.Log();
    return status;
  }
  // A short complete recording to damage.
  void RecordShort() {
    test::ChildProcess sim(
        {SIM_SERVER_PATH, "--scenario", "trot", "--duration", "1.5", "--record", dir_},
        dir_ + "_sim.log");
    ASSERT_EQ(sim.Wait(300.0), 0) << sim.Log();
  }
  struct Replay {
    int status;
    std::string log;
  };
  Replay RunReplay() {
    test::ChildProcess r({ESTIMATOR_REPLAY_PATH, dir_, "--settle", "0.2"}, dir_ + "_replay.log");
    const int status = r.Wait(300.0);
    return {status, r.Log()};
  }
  std::string dir_, sim_log_;
};

constexpr long kEnoughBytes = 800 * 1000;  // ~1300 rows of sensors.csv, > 1 s simulated

void ExpectInterruptedRecordingComplete(const std::string& dir, const std::string& signal_name) {
  const std::string summary = ReadFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"interrupted_by\": \"" + signal_name + "\""), std::string::npos)
      << summary;
  for (const char* f : {"sensors.csv", "truth.csv", "commands.csv"}) {
    const std::string text = ReadFile(dir + "/" + f);
    ASSERT_FALSE(text.empty()) << f;
    EXPECT_EQ(text.back(), '\n') << f << " ends inside a row";
  }
  EXPECT_EQ(Lines(ReadFile(dir + "/sensors.csv")).size(),
            Lines(ReadFile(dir + "/truth.csv")).size());
}

TEST_F(RecordingSurvival, SigintFinishesRowsAndWritesInterruptedSummary) {
  EXPECT_EQ(RecordAndSignal(SIGINT, kEnoughBytes), 128 + SIGINT) << sim_log_;
  ExpectInterruptedRecordingComplete(dir_, "SIGINT");
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_EQ(r.log.find("cut off"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("metrics written"), std::string::npos) << r.log;
}

TEST_F(RecordingSurvival, SigtermFinishesRowsAndWritesInterruptedSummary) {
  EXPECT_EQ(RecordAndSignal(SIGTERM, kEnoughBytes), 128 + SIGTERM) << sim_log_;
  ExpectInterruptedRecordingComplete(dir_, "SIGTERM");
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 0) << r.log;
}

TEST_F(RecordingSurvival, CompletedRunSaysNotInterrupted) {
  RecordShort();
  EXPECT_NE(ReadFile(dir_ + "/summary.json").find("\"interrupted\": false"), std::string::npos);
}

TEST_F(RecordingSurvival, SigkilledRecordingReplaysUpToLastCompleteRow) {
  EXPECT_EQ(RecordAndSignal(SIGKILL, kEnoughBytes), -SIGKILL);
  EXPECT_FALSE(fs::exists(dir_ + "/summary.json"));
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 0) << r.log;
  for (const char* f : {"sensors.csv", "truth.csv"}) {
    const std::string text = ReadFile(dir_ + "/" + f);
    if (!text.empty() && text.back() != '\n') {  // killed inside a row (the usual case)
      const std::string where = std::string(f) + ":" + std::to_string(Lines(text).size());
      EXPECT_NE(r.log.find(where + ": last row is cut off"), std::string::npos)
          << "no warning naming " << where << ":\n"
          << r.log;
    }
  }
}

TEST_F(RecordingSurvival, RecordingCutInsideARowReplaysWithWarningNamingFileAndLine) {
  RecordShort();
  const std::string path = dir_ + "/sensors.csv";
  std::string text = ReadFile(path);
  const size_t rows = Lines(text).size();
  text.resize(text.size() - 40);  // the last row loses its end, as after a full disk
  WriteFile(path, text);
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("sensors.csv:" + std::to_string(rows) + ": last row is cut off"),
            std::string::npos)
      << r.log;
}

TEST_F(RecordingSurvival, DuplicatedTruthRowsRefusedNamingFileAndLine) {
  RecordShort();
  std::vector<std::string> lines = Lines(ReadFile(dir_ + "/truth.csv"));
  lines.insert(lines.begin() + 501, lines[500]);  // line 501 repeated as line 502
  WriteFile(dir_ + "/truth.csv", Join(lines));
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("truth.csv:502: duplicated seq"), std::string::npos) << r.log;
}

TEST_F(RecordingSurvival, ReversedSensorRowsRefusedNamingFileAndLine) {
  RecordShort();
  std::vector<std::string> lines = Lines(ReadFile(dir_ + "/sensors.csv"));
  std::reverse(lines.begin() + 1, lines.end());
  WriteFile(dir_ + "/sensors.csv", Join(lines));
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("sensors.csv:3: seq"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("goes backwards"), std::string::npos) << r.log;
}

TEST_F(RecordingSurvival, NanInTruthRefusedNamingFileLineAndColumn) {
  RecordShort();
  std::vector<std::string> lines = Lines(ReadFile(dir_ + "/truth.csv"));
  // Third column is LF_contact; the fourth LF_normal_force_n.
  std::string& row = lines[700];
  size_t p = 0;
  for (int c = 0; c < 3; ++c) p = row.find(',', p) + 1;
  row.replace(p, row.find(',', p) - p, "nan");
  WriteFile(dir_ + "/truth.csv", Join(lines));
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 1) << r.log;
  EXPECT_NE(r.log.find("truth.csv:701: column 'LF_normal_force_n'"), std::string::npos) << r.log;
}

TEST_F(RecordingSurvival, ShortTruthWarnsNamingTheFile) {
  RecordShort();
  std::vector<std::string> lines = Lines(ReadFile(dir_ + "/truth.csv"));
  lines.resize(lines.size() / 2);
  WriteFile(dir_ + "/truth.csv", Join(lines));
  const Replay r = RunReplay();
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_NE(r.log.find("truth.csv has " + std::to_string(lines.size() - 1) + " rows"),
            std::string::npos)
      << r.log;
  const std::string metrics = ReadFile(dir_ + "/estimator_metrics.json");
  EXPECT_NE(metrics.find("\"truth_rows\": " + std::to_string(lines.size() - 1)), std::string::npos);
}

}  // namespace
}  // namespace legwheel
