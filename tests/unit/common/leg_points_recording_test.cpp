// legs.csv and scene.json: the columns viewers look up, values to 1 um, the terrain written.
#include "legwheel/leg_points_recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "legwheel/recording.hpp"

namespace legwheel {
namespace {

std::string TempPath(const std::string& name) {
  return "/tmp/legwheel_test_" + std::to_string(getpid()) + "_" + name;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

TEST(LegPointsRecording, RowHasNamedColumnPerLegSidePointAxisAndMicrometreValues) {
  const std::string path = TempPath("legs.csv");
  LegPointsSample row;
  row.seq = 42;
  row.stamp_s = 0.042;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int side = 0; side < kNumLegSides; ++side) {
      for (int p = 0; p < kNumJointPoints; ++p) {
        row.p_H[leg][side][p] = {0.01 * p + 0.1 * leg + 1e-7, -0.02 * p - side * 0.00123456};
      }
    }
  }
  {
    LegPointsCsvWriter w(path);
    w.Write(row);
  }
  std::ifstream in(path);
  std::string header, values;
  std::getline(in, header);
  std::getline(in, values);
  const auto names = Split(header);
  const auto cells = Split(values);
  ASSERT_EQ(names.size(), 2u + kNumLegs * kNumLegSides * kNumJointPoints * 2);
  ASSERT_EQ(cells.size(), names.size());
  EXPECT_EQ(names[0], "seq");
  EXPECT_EQ(names[2], "LF_R_A_x");
  EXPECT_EQ(names[3], "LF_R_A_z");
  EXPECT_EQ(names.back(), "LH_L_L_z");
  EXPECT_EQ(cells[0], "42");
  // RH (leg 2), side L, point G (6), z: column 2 + ((2 * 2 + 1) * 10 + 6) * 2 + 1.
  const size_t col = 2 + ((2 * 2 + 1) * 10 + 6) * 2 + 1;
  EXPECT_EQ(names[col], "RH_L_G_z");
  EXPECT_NEAR(std::atof(cells[col].c_str()), row.p_H[2][1][6][1],
              0.5e-6 + 1e-12);  // %.6f: 1 um steps
  std::remove(path.c_str());
}

TEST(LegPointsRecording, SceneJsonNamesBarsRimsAndStairs) {
  const std::string path = TempPath("scene.json");
  SceneInfo info;
  info.rim_radius_m = 0.1;
  info.terrain = {true, 3, 0.12, 0.3, 0.6};
  WriteSceneJson(path, info);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"frame\": \"H\""), std::string::npos);
  EXPECT_NE(text.find("\"bars\": [[\"O\", \"A\", \"B\"]"), std::string::npos);
  EXPECT_NE(text.find("\"center\": \"U\", \"from\": \"H\", \"to\": \"F\""), std::string::npos);
  EXPECT_NE(text.find("\"terrain\": {\"type\": \"stairs\", \"count\": 3"), std::string::npos);
  std::remove(path.c_str());
}

TEST(LegPointsRecording, UnwritablePathThrowsNamingIt) {
  try {
    LegPointsCsvWriter w("/nonexistent_dir/legs.csv");
    FAIL() << "no exception";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/legs.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace legwheel
