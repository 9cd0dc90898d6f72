#include "legwheel/sim/sim_config.hpp"

#include <gtest/gtest.h>

#include "legwheel/config_reader.hpp"
#include "sim_test_util.hpp"

namespace legwheel::sim {
namespace {

TEST(SimConfigLoad, ShippedFileLoadsInSiUnits) {
  const SimConfig c = test::Config();
  EXPECT_DOUBLE_EQ(c.physics.PhysicsDt(), 1.0 / (c.physics.control_rate_hz * c.physics.substeps));
  EXPECT_LE(c.physics.PhysicsDt(), 1e-3);
  EXPECT_NEAR(c.truth.fall_tilt_rad, 30.0 * test::kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(c.noise.gyro_sigma, 0.01);
  EXPECT_DOUBLE_EQ(c.noise.torque_sigma, 0.01);
  EXPECT_EQ(c.physics.solver, SolverKind::kPgs);
  EXPECT_EQ(c.physics.stop_solver, SolverKind::kDantzig);
}

TEST(SimConfigLoad, SolverNames) {
  const SimConfig c =
      LoadSimConfigFromString("physics:\n  solver: adaptive\n  stop_solver: pgs\n", "inline");
  EXPECT_EQ(c.physics.solver, SolverKind::kAdaptive);
  EXPECT_EQ(c.physics.stop_solver, SolverKind::kPgs);
  EXPECT_EQ(LoadSimConfigFromString("physics:\n  solver: dantzig\n", "inline").physics.solver,
            SolverKind::kDantzig);
  EXPECT_THROW(LoadSimConfigFromString("physics:\n  solver: lemke\n", "inline"), ConfigError);
  EXPECT_THROW(LoadSimConfigFromString("physics:\n  stop_solver: adaptive\n", "inline"),
               ConfigError);
  EXPECT_THROW(LoadSimConfigFromString("physics:\n  dantzig_cfm: -1\n", "inline"), ConfigError);
}

TEST(SimConfigLoad, BadValueNamesKeyAndRange) {
  try {
    LoadSimConfigFromString("physics:\n  solver_iterations: 0\n", "inline");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.solver_iterations"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LoadSimConfigFromString("terrain:\n  type: ice\n", "inline"), ConfigError);
  EXPECT_THROW(LoadSimConfigFromString("sensors:\n  gyro_sigmaa: 0.1\n", "inline"), ConfigError);
}

TEST(SimConfigSchema, ShippedFileEqualsStructDefaults) {
  const auto shipped = DescribeFields(test::Config(), VisitSimConfig);
  const auto defaults = DescribeFields(SimConfig{}, VisitSimConfig);
  for (const std::string& d : ConfigFieldDifferences(shipped, defaults)) ADD_FAILURE() << d;
}

TEST(SimConfigSchema, ShippedFileSetsEveryKey) {
  const ConfigReader file = ConfigReader::FromFile(DefaultConfigPath("sim.yaml"));
  for (const ConfigFieldInfo& f : DescribeFields(SimConfig{}, VisitSimConfig)) {
    EXPECT_TRUE(file.Has(f.path)) << f.path;
  }
}

TEST(SimConfigSchema, MinIterationsAboveMaxIsRefused) {
  try {
    LoadSimConfigFromString("physics:\n  solver_iterations: 5\n  min_solver_iterations: 6\n",
                            "inline");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.min_solver_iterations"), std::string::npos)
        << e.what();
  }
}

TEST(SimConfigSchema, ValidatorRefusesProgrammaticValueOutsideTheFileRange) {
  SimConfig c;
  c.motor.theta_stop_margin_rad = DegToRad(20.0);  // file range [0, 10] deg
  EXPECT_THROW(ValidateSimConfig(c), ConfigError);
}

}  // namespace
}  // namespace legwheel::sim
