// CSV recordings: exact round trip, clear errors on malformed or out-of-order files, a cut
// last row skipped with a warning, write failures reported.
#include "legwheel/recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

namespace legwheel {
namespace {

std::string TempPath(const std::string& name) {
  return "/tmp/legwheel_test_" + std::to_string(getpid()) + "_" + name;
}

TEST(Recording, SensorSamplesRoundTripBitForBit) {
  const std::string path = TempPath("sensors.csv");
  std::vector<SensorSample> rows(3);
  for (int k = 0; k < 3; ++k) {
    rows[k].seq = 1000000000000ull + k;
    rows[k].stamp_s = 0.001 * k + 1e-17;
    rows[k].robot_id = 7;
    for (int m = 0; m < kNumMotors; ++m) {
      rows[k].motor_angle_rad[m] = 0.1 * m + 1.0 / 3.0;
      rows[k].motor_torque_nm[m] = -0.7 * m;
    }
    rows[k].accel_B = {0.0, 1e-300, 9.81};
    rows[k].q_WB = {0.9, 0.1, -0.2, 0.3};
  }
  {
    CsvWriter<SensorSample> w(path);
    for (const auto& r : rows) w.Write(r);
  }
  const auto back = ReadCsv<SensorSample>(path);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(back[k].seq, rows[k].seq);
    EXPECT_EQ(back[k].stamp_s, rows[k].stamp_s);
    EXPECT_EQ(back[k].motor_angle_rad, rows[k].motor_angle_rad);
    EXPECT_EQ(back[k].accel_B, rows[k].accel_B);
    EXPECT_EQ(back[k].q_WB, rows[k].q_WB);
  }
  std::remove(path.c_str());
}

TEST(Recording, TruthColumnsNameLegsAndSegmentsRoundTrip) {
  const auto cols = CsvColumns<GroundTruth>();
  EXPECT_NE(std::find(cols.begin(), cols.end(), "RH_p_contact_W_z"), cols.end());
  const std::string path = TempPath("truth.csv");
  GroundTruth t;
  t.legs[kRH].contact = true;
  t.legs[kRH].segment = RimSegment::kLowerL;
  t.legs[kRH].alpha_rad = 0.25;
  {
    CsvWriter<GroundTruth> w(path);
    w.Write(t);
  }
  const auto back = ReadCsv<GroundTruth>(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].legs[kRH].contact);
  EXPECT_EQ(back[0].legs[kRH].segment, RimSegment::kLowerL);
  EXPECT_EQ(back[0].legs[kRH].alpha_rad, 0.25);
  std::remove(path.c_str());
}

TEST(Recording, MalformedValueIsReportedWithLineAndColumn) {
  const std::string path = TempPath("bad.csv");
  {
    CsvWriter<MotorCommand> w(path);
    w.Write(MotorCommand{});
  }
  {
    std::ofstream out(path, std::ios::app);
    out << "2,0.002,0,0,0,abc,0,0,0,0\n";
  }
  try {
    ReadCsv<MotorCommand>(path);
    FAIL() << "no error";
  } catch (const RecordingError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(":3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("motor_angle_rad_RF_L"), std::string::npos) << msg;
  }
  std::remove(path.c_str());
}

TEST(Recording, WrongHeaderIsRejected) {
  const std::string path = TempPath("hdr.csv");
  {
    std::ofstream out(path);
    out << "seq,stamp\n1,2\n";
  }
  EXPECT_THROW(ReadCsv<MotorCommand>(path), RecordingError);
  std::remove(path.c_str());
}

// --- damaged recordings -------------------------------------------------------------------

template <class T>
std::string WriteRows(const std::string& name, const std::vector<T>& rows) {
  const std::string path = TempPath(name);
  CsvWriter<T> w(path);
  for (const auto& r : rows) w.Write(r);
  w.Flush();
  return path;
}

std::vector<MotorCommand> Commands(int n) {
  std::vector<MotorCommand> rows(n);
  for (int k = 0; k < n; ++k) {
    rows[k].seq = k;
    rows[k].stamp_s = 0.001 * k;
  }
  return rows;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadCsv<MotorCommand>(path);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "no error";
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Recording, CutLastRowIsSkippedWithWarningNamingFileAndLine) {
  const std::string path = WriteRows("cut.csv", Commands(4));
  std::string text = ReadAll(path);
  text.resize(text.size() - 5);  // line 5 (the 4th row) loses its end
  std::ofstream(path, std::ios::trunc) << text;
  std::vector<std::string> warnings;
  const auto rows = ReadCsv<MotorCommand>(path, &warnings);
  EXPECT_EQ(rows.size(), 3u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(path + ":5: last row is cut off"), std::string::npos) << warnings[0];
  std::remove(path.c_str());
}

TEST(Recording, CompleteFileGivesNoWarning) {
  const std::string path = WriteRows("whole.csv", Commands(4));
  std::vector<std::string> warnings;
  EXPECT_EQ(ReadCsv<MotorCommand>(path, &warnings).size(), 4u);
  EXPECT_TRUE(warnings.empty());
  std::remove(path.c_str());
}

TEST(Recording, ShortRowInTheMiddleIsStillAnError) {
  const std::string path = WriteRows("short.csv", Commands(2));
  std::ofstream(path, std::ios::app) << "2,0.002,0\n3,0.003,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(ErrorOf(path).find(":4: 3 columns, expected 10"), std::string::npos) << ErrorOf(path);
  std::remove(path.c_str());
}

TEST(Recording, DuplicatedSeqIsRefusedNamingTheLine) {
  auto rows = Commands(4);
  rows.insert(rows.begin() + 2, rows[1]);
  const std::string path = WriteRows("dup.csv", rows);
  EXPECT_NE(ErrorOf(path).find(":4: duplicated seq 1"), std::string::npos) << ErrorOf(path);
  std::remove(path.c_str());
}

TEST(Recording, SeqGoingBackwardsIsRefusedNamingTheLine) {
  auto rows = Commands(4);
  std::reverse(rows.begin(), rows.end());
  const std::string path = WriteRows("rev.csv", rows);
  EXPECT_NE(ErrorOf(path).find(":3: seq 2 goes backwards"), std::string::npos) << ErrorOf(path);
  std::remove(path.c_str());
}

TEST(Recording, NonIncreasingStampIsRefusedNamingTheLine) {
  auto rows = Commands(4);
  rows[2].stamp_s = rows[1].stamp_s;
  const std::string path = WriteRows("stamp.csv", rows);
  EXPECT_NE(ErrorOf(path).find(":4: stamp_s"), std::string::npos) << ErrorOf(path);
  std::remove(path.c_str());
}

TEST(Recording, NegativeSeqIsRefusedNotWrapped) {
  const std::string path = WriteRows("neg.csv", Commands(1));
  std::ofstream(path, std::ios::app) << "-1,0.002,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(ErrorOf(path).find(":3: column 'seq': cannot parse '-1'"), std::string::npos)
      << ErrorOf(path);
  std::remove(path.c_str());
}

std::string TruthError(const std::function<void(GroundTruth*)>& damage) {
  std::vector<GroundTruth> rows(2);
  rows[1].seq = 1;
  rows[1].stamp_s = 0.001;
  damage(&rows[1]);
  const std::string path = WriteRows("truth_bad.csv", rows);
  std::string msg = "no error";
  try {
    ReadCsv<GroundTruth>(path);
  } catch (const RecordingError& e) {
    msg = e.what();
  }
  std::remove(path.c_str());
  return msg;
}

TEST(Recording, NanTruthIsRefusedNamingLineAndColumn) {
  const std::string msg = TruthError([](GroundTruth* t) { t->legs[kRH].p_contact_H[1] = NAN; });
  EXPECT_NE(msg.find(":3: column 'RH_p_contact_H_z'"), std::string::npos) << msg;
}

TEST(Recording, TruthSegmentOutOfRangeIsRefused) {
  const std::string msg =
      TruthError([](GroundTruth* t) { t->legs[kLF].segment = static_cast<RimSegment>(7); });
  EXPECT_NE(msg.find(":3: column 'LF_segment': 7 is outside [-1, 4]"), std::string::npos) << msg;
}

TEST(Recording, TruthContactFlagOtherThanZeroOrOneIsRefused) {
  const std::string path = TempPath("flag.csv");
  {
    CsvWriter<GroundTruth> w(path);
    w.Write(GroundTruth{});
  }
  std::string text = ReadAll(path);
  const size_t row = text.find('\n') + 1;
  const size_t flag = text.find(',', text.find(',', row) + 1) + 1;  // third column: LF_contact
  text.replace(flag, 1, "2");
  std::ofstream(path, std::ios::trunc) << text;
  try {
    ReadCsv<GroundTruth>(path);
    FAIL() << "no error";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("column 'LF_contact': 2 is outside [0, 1]"),
              std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

TEST(Recording, FailedWriteIsReportedByFlush) {
  CsvWriter<MotorCommand> w("/dev/full");  // every write fails with ENOSPC
  for (const auto& r : Commands(10)) w.Write(r);
  try {
    w.Flush();
    FAIL() << "no error";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legwheel
