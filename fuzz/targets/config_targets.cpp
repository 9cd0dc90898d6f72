// Fuzz targets of the YAML loaders: the bytes are a config or gait file. A ConfigError (or any
// other exception, which the mains report as a clean error) is an accepted answer.
#include <exception>
#include <string>

#include "fuzz_targets.hpp"
#include "legwheel/estimator/estimator.hpp"
#include "legwheel/gaits/gait.hpp"
#include "legwheel/robot_description.hpp"
#include "legwheel/sim/sim_config.hpp"

namespace legwheel::fuzz {
namespace {

template <class Load>
int Try(const uint8_t* data, size_t size, Load&& load) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    load(text);
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace

int FuzzRobotConfig(const uint8_t* data, size_t size) {
  return Try(data, size,
             [](const std::string& t) { (void)LoadRobotDescriptionFromString(t, "fuzz.yaml"); });
}

int FuzzSimConfig(const uint8_t* data, size_t size) {
  return Try(data, size,
             [](const std::string& t) { (void)sim::LoadSimConfigFromString(t, "fuzz.yaml"); });
}

int FuzzEstimatorConfig(const uint8_t* data, size_t size) {
  return Try(data, size,
             [](const std::string& t) { (void)LoadEstimatorConfigFromString(t, "fuzz.yaml"); });
}

int FuzzGaitConfig(const uint8_t* data, size_t size) {
  return Try(data, size,
             [](const std::string& t) { (void)gaits::LoadGaitFromString(t, "fuzz.yaml", {}); });
}

}  // namespace legwheel::fuzz
