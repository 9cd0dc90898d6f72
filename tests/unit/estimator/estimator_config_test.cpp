// config/estimator.yaml: one visit function for every key, the shipped file equals the struct
// defaults and sets every key, programmatic configs are range-checked by the same function.
#include <gtest/gtest.h>

#include <string>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/estimator.hpp"

namespace legwheel {
namespace {

const std::string kPath = std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/estimator.yaml";

TEST(EstimatorConfigSchema, ShippedFileEqualsStructDefaults) {
  const auto shipped = DescribeFields(LoadEstimatorConfig(kPath), VisitEstimatorConfig);
  const auto defaults = DescribeFields(EstimatorConfig{}, VisitEstimatorConfig);
  for (const std::string& d : ConfigFieldDifferences(shipped, defaults)) ADD_FAILURE() << d;
}

TEST(EstimatorConfigSchema, ShippedFileSetsEveryKey) {
  const ConfigReader file = ConfigReader::FromFile(kPath);
  for (const ConfigFieldInfo& f : DescribeFields(EstimatorConfig{}, VisitEstimatorConfig)) {
    EXPECT_TRUE(file.Has(f.path)) << f.path;
  }
}

TEST(EstimatorConfigSchema, DegreeKeysAreRadiansAfterLoad) {
  const EstimatorConfig c = LoadEstimatorConfigFromString(
      "localisation:\n  grid_step_deg: 10\ndetector:\n  stop_theta_tol_deg: 2\n", "inline");
  EXPECT_EQ(c.localisation.grid_step_rad, 10.0 * M_PI / 180.0);
  EXPECT_EQ(c.detector.stop_theta_tol_rad, 2.0 * M_PI / 180.0);
}

TEST(EstimatorConfigSchema, ValidatorRefusesProgrammaticValueOutsideTheFileRange) {
  EstimatorConfig c;
  c.detector.exit_score = 5.0;  // file range [0.01, 3]
  try {
    ValidateEstimatorConfig(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("detector.exit_score"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.01, 3]"), std::string::npos) << e.what();
  }
}

TEST(EstimatorConfigSchema, ValidatorRefusesProgrammaticAngleOutsideTheFileRange) {
  EstimatorConfig c;
  c.localisation.grid_step_rad = DegToRad(1.0);  // file range [1.5, 45] deg
  EXPECT_THROW(ValidateEstimatorConfig(c), ConfigError);
}

// The joint-row activity's window lives in fixed storage of kMaxStopActivityWindowSamples.
TEST(EstimatorConfigSchema, ActivityWindowLongerThanItsStorageIsRefused) {
  EstimatorConfig c;
  c.detector.stop_activity_window_s = 0.2;  // in the file range, but 200 samples at 1 kHz
  try {
    ValidateEstimatorConfig(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("detector.stop_activity_window_s"), std::string::npos)
        << e.what();
  }
  c.detector.stop_activity_window_s = 0.128;
  EXPECT_NO_THROW(ValidateEstimatorConfig(c));
}

// The stillness prior's window lives in fixed storage of kMaxStillWindowSamples.
TEST(EstimatorConfigSchema, StillWindowLongerThanItsStorageIsRefused) {
  EstimatorConfig c;
  c.localisation.still_window_s = 0.5;  // in the file range, but 500 + 20 samples at 1 kHz
  try {
    ValidateEstimatorConfig(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("localisation.still_window_s"), std::string::npos)
        << e.what();
  }
  c.localisation.still_window_s = 0.4;
  EXPECT_NO_THROW(ValidateEstimatorConfig(c));
}

}  // namespace
}  // namespace legwheel
