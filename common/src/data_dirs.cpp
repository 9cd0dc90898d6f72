#include "legwheel/data_dirs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <climits>
#include <cstdlib>

namespace legwheel {

std::string InstalledDataDir(const std::string& sub) {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return "";
  std::string exe(buf.data(), static_cast<size_t>(n));
  const size_t slash = exe.find_last_of('/');
  if (slash == std::string::npos) return "";
  const std::string dir = exe.substr(0, slash) + "/../share/legwheel/" + sub;
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
  std::array<char, PATH_MAX> real{};
  return realpath(dir.c_str(), real.data()) != nullptr ? std::string(real.data()) : dir;
}

std::string DataDir(const char* env_var, const std::string& sub,
                    const std::string& compiled_default) {
  const char* env = std::getenv(env_var);
  if (env != nullptr && *env != '\0') return env;
  const std::string installed = InstalledDataDir(sub);
  return installed.empty() ? compiled_default : installed;
}

}  // namespace legwheel
