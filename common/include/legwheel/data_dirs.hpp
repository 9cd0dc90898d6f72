// Where the shipped data (config files, gait files) is found at run time.
#pragma once

#include <string>

namespace legwheel {

/// The data folder `<prefix>/share/legwheel/<sub>` of an installed copy (`cmake --install`),
/// found from this executable's own path as `<bin>/../share/legwheel/<sub>`; "" when that
/// folder does not exist (running from the build tree).
std::string InstalledDataDir(const std::string& sub);

/// First match of: the environment variable `env_var` (if set and non-empty), the installed
/// data folder `sub` (InstalledDataDir), `compiled_default` (the source tree's folder).
std::string DataDir(const char* env_var, const std::string& sub,
                    const std::string& compiled_default);

}  // namespace legwheel
