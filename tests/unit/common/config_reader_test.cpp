// Config validation: bad values stop start-up with the key and its allowed range; the robot
// description has one visit function for every key, the shipped file equals the struct
// defaults, and a physically impossible robot is refused at load naming the keys involved.
#include "legwheel/config_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "legwheel/robot_description.hpp"

namespace legwheel {
namespace {

std::string RobotPath() { return std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/robot.yaml"; }

std::string DefaultRobotYaml() {
  std::ifstream in(RobotPath());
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

TEST(RobotConfig, ShippedFileEqualsStructDefaults) {
  const auto shipped = DescribeFields(LoadRobotDescription(RobotPath()), VisitRobotDescription);
  const auto defaults = DescribeFields(RobotDescription{}, VisitRobotDescription);
  for (const std::string& d : ConfigFieldDifferences(shipped, defaults)) ADD_FAILURE() << d;
  EXPECT_EQ(shipped.size(), defaults.size());
}

TEST(RobotConfig, ShippedLinkageEqualsDefaultBuiltLinkage) {
  const RobotDescription shipped = LoadRobotDescription(RobotPath());
  const LinkageGeometry& g = RobotDescription{}.linkage;
  const LinkageGeometry built =
      MakeLinkageGeometry(g.R, g.r, g.theta0, g.arc_HF, g.arc_BC, g.l1_over_R, g.l4_over_R,
                          g.l5_over_R, g.l6_over_R, g.rim_width);
  EXPECT_EQ(shipped.linkage.l7, built.l7);
  EXPECT_EQ(shipped.linkage.angle_BCF, built.angle_BCF);
  for (int leg = 0; leg < kNumLegs; ++leg)
    EXPECT_EQ(shipped.p_BoH_B[leg], RobotDescription{}.p_BoH_B[leg]);
}

TEST(RobotConfig, ImpossibleLinkageIsRefusedNamingTheArcKeys) {
  std::string yaml = Replace(DefaultRobotYaml(), "arc_HF_deg: 130", "arc_HF_deg: 90");
  yaml = Replace(yaml, "arc_BC_deg: 101", "arc_BC_deg: 150");
  yaml = Replace(yaml, "theta0_deg: 17", "theta0_deg: 45");
  yaml = Replace(yaml, "theta_min_deg: 17", "theta_min_deg: 45");
  const std::string msg = LoadError(yaml);
  EXPECT_NE(msg.find("cannot close"), std::string::npos) << msg;
  EXPECT_NE(msg.find("linkage.arc_HF_deg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("linkage.arc_BC_deg"), std::string::npos) << msg;
}

// Bars in range one by one whose crank tip A cannot be reached by bar A-E at large theta.
TEST(RobotConfig, LinkageThatOpensOnlyPartOfItsRangeIsRefusedNamingTheBars) {
  std::string yaml = Replace(DefaultRobotYaml(), "l5_over_R: 0.9", "l5_over_R: 0.3");
  yaml = Replace(yaml, "l6_over_R: 0.4 ", "l6_over_R: 0.1 ");
  const std::string msg = LoadError(yaml);
  EXPECT_NE(msg.find("cannot close at theta"), std::string::npos) << msg;
  EXPECT_NE(msg.find("linkage.l5_over_R"), std::string::npos) << msg;
}

TEST(RobotConfig, ThetaMinBelowTheta0IsRefused) {
  const std::string msg =
      LoadError(Replace(DefaultRobotYaml(), "theta_min_deg: 17", "theta_min_deg: 10"));
  EXPECT_NE(msg.find("joint_limits.theta_min_deg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("linkage.theta0_deg"), std::string::npos) << msg;
}

TEST(RobotConfig, ComplexKeyIsAConfigErrorNamingTheFile) {
  const std::string msg = LoadError(
      Replace(DefaultRobotYaml(), "  speed_limit_radps: 30.0", "  ? speed_limit_radps: 30.0"));
  EXPECT_NE(msg.find("robot.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("complex keys"), std::string::npos) << msg;
}

TEST(RobotConfig, ProgrammaticOutOfRangeValueIsRefusedByTheValidator) {
  RobotDescription d = LoadRobotDescription(RobotPath());
  d.body.mass_kg = -1.0;
  try {
    ValidateRobotDescription(d, "built robot");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("body.mass"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legwheel
