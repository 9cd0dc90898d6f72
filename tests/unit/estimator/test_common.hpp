#pragma once
#include <string>

#include "legwheel/estimator/estimator.hpp"
#include "legwheel/robot_description.hpp"

namespace legwheel::test {
inline RobotDescription TestRobot() {
  return LoadRobotDescription(std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/robot.yaml");
}
inline EstimatorConfig TestConfig() {
  return LoadEstimatorConfig(std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/estimator.yaml");
}
}  // namespace legwheel::test
