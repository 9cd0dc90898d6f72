// Reading and validation of the estimator.yaml `adaptation:` section (internal header).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "legwheel/config_reader.hpp"
#include "legwheel/estimator/adaptation.hpp"

namespace legwheel {

/// The `adaptation.*` keys, for RejectUnknownKeys.
const std::vector<std::string>& AdaptationKeys();
/// Reads and range-checks them (ConfigError names the key, value and range).
AdaptationConfig ReadAdaptationConfig(const ConfigReader& r);
/// Cross-checks of a programmatically built config; require(ok, message) throws.
void ValidateAdaptationConfig(const AdaptationConfig& a,
                              const std::function<void(bool, const std::string&)>& require);

}  // namespace legwheel
