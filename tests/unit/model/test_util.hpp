// Shared helpers of the model tests.
#pragma once

#include <cmath>
#include <string>

#include "legwheel/robot_description.hpp"

namespace legwheel::test {

constexpr double kDeg = M_PI / 180.0;

/// The shipped default robot description (config/robot.yaml).
inline const RobotDescription& DefaultRobot() {
  static const RobotDescription robot =
      LoadRobotDescription(std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/robot.yaml");
  return robot;
}

}  // namespace legwheel::test
