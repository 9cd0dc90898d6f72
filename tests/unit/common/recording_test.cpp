// CSV recordings: exact round trip and clear errors on malformed files.
#include "legwheel/recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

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

}  // namespace
}  // namespace legwheel
