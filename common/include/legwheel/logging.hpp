// The one logging entry point: a named spdlog logger per process or library.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace legwheel {

/// Returns the logger called `name`, creating a stderr logger on first use (thread-safe).
std::shared_ptr<spdlog::logger> GetLogger(const std::string& name);

/// Sets the level of every logger ("trace".."off"); throws std::invalid_argument otherwise.
void SetLogLevel(const std::string& level);

}  // namespace legwheel
