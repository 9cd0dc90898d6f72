#include "legwheel/transport/transport_options.hpp"

#include <cctype>
#include <cstdlib>

namespace legwheel::transport {

uint32_t DefaultDomainId() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 232) return 0;
  return static_cast<uint32_t>(v);
}

std::string NormalizeNamespace(const std::string& ns) {
  size_t b = 0, e = ns.size();
  while (b < e && ns[b] == '/') ++b;
  while (e > b && ns[e - 1] == '/') --e;
  std::string out = ns.substr(b, e - b);
  bool token_start = true;
  for (char c : out) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/';
    if (!ok || (c == '/' && token_start) ||
        (token_start && std::isdigit(static_cast<unsigned char>(c)))) {
      throw TransportError("invalid ROS 2 namespace '" + ns +
                           "': expected tokens of [A-Za-z0-9_] (not starting with a digit) "
                           "separated by single '/'");
    }
    token_start = (c == '/');
  }
  return out;
}

std::string MakeTopicName(const std::string& ns, const std::string& leaf) {
  return ns.empty() ? "rt/" + leaf : "rt/" + ns + "/" + leaf;
}

}  // namespace legwheel::transport
