// Shared set-up of the gait tests: the shipped robot description.
#pragma once

#include <string>

#include "legwheel/robot_description.hpp"

namespace legwheel::gaits::test {

inline const RobotDescription& Robot() {
  static const RobotDescription robot =
      LoadRobotDescription(std::string(LEGWHEEL_TEST_CONFIG_DIR) + "/robot.yaml");
  return robot;
}

}  // namespace legwheel::gaits::test
