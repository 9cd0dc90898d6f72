// Config validation: bad values stop start-up with the key and its allowed range.
#include "legwheel/config_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "legwheel/robot_description.hpp"

namespace legwheel {
namespace {

std::string DefaultRobotYaml() {
  std::ifstream in(std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/robot.yaml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Returns the ConfigError message of loading `yaml`, or "" if it loaded.
std::string LoadError(const std::string& yaml) {
  try {
    LoadRobotDescriptionFromString(yaml, "robot.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(RobotConfig, DefaultFileLoads) { EXPECT_EQ(LoadError(DefaultRobotYaml()), ""); }

TEST(RobotConfig, MissingKeyIsRejectedNamingIt) {
  const std::string msg = LoadError(Replace(DefaultRobotYaml(), "  crank: 0.04\n", ""));
  EXPECT_NE(msg.find("leg_mass.crank"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(RobotConfig, NegativeMassIsRejectedWithRange) {
  const std::string msg =
      LoadError(Replace(DefaultRobotYaml(), "upper_rim: 0.17", "upper_rim: -0.17"));
  EXPECT_NE(msg.find("leg_mass.upper_rim"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-0.17"), std::string::npos) << msg;
  EXPECT_NE(msg.find("range"), std::string::npos) << msg;
}

TEST(RobotConfig, ReversedThetaLimitsAreRejected) {
  std::string yaml = Replace(DefaultRobotYaml(), "theta_min_deg: 17", "theta_min_deg: 150");
  yaml = Replace(yaml, "theta_max_deg: 160", "theta_max_deg: 30");
  const std::string msg = LoadError(yaml);
  EXPECT_NE(msg.find("joint_limits.theta_max_deg"), std::string::npos) << msg;
}

TEST(RobotConfig, NonNumberIsRejectedNamingKey) {
  const std::string msg = LoadError(Replace(DefaultRobotYaml(), "mass: 19.0", "mass: heavy"));
  EXPECT_NE(msg.find("body.mass"), std::string::npos) << msg;
}

TEST(RobotConfig, MisspeltKeyIsRejected) {
  const std::string msg = LoadError(Replace(DefaultRobotYaml(), "gravity:", "gravty:"));
  EXPECT_NE(msg.find("gravty"), std::string::npos) << msg;
}

TEST(RobotConfig, WrongListLengthIsRejected) {
  const std::string msg =
      LoadError(Replace(DefaultRobotYaml(), "size: [0.62, 0.33, 0.17]", "size: [0.62, 0.33]"));
  EXPECT_NE(msg.find("body.size"), std::string::npos) << msg;
}

TEST(ConfigReader, MissingFileNamesThePath) {
  try {
    ConfigReader::FromFile("/nonexistent/robot.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
  }
}

TEST(ConfigReader, SectionKeysCarryTheirFullPathInErrors) {
  const ConfigReader cfg = ConfigReader::FromString("a:\n  b:\n    c: 5\n", "x.yaml");
  try {
    cfg.Section("a").Section("b").Number("c", 0.0, 1.0);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'a.b.c'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legwheel
